#include "progress.h"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace surge::cli {

Progress::Progress(std::string label, long total)
    : label_(std::move(label)),
      total_(total),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(Clock::now()),
      last_(start_) {}

void Progress::update(long done, const std::string& detail) {
  const auto now = Clock::now();
  // Terminal: redraw at most 10 times a second. Log: a line every 5 seconds.
  const auto interval = terminal_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5000);
  if (now - last_ < interval && done != total_) return;
  if (!terminal_ && done == total_ && !shown_) return;  // Short run: stay silent.
  last_ = now;
  shown_ = true;
  const int percent = total_ > 0 ? static_cast<int>(100 * done / total_) : 100;
  // Rate and time left from the whole run so far.
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double left = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
  char speed[64];
  std::snprintf(speed, sizeof speed, "%.1f/s, ETA %.0f s", rate, left);
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s: %ld/%ld (%d%%) %s, %s", label_.c_str(), done, total_, percent, speed,
                 detail.c_str());
  } else {
    std::fprintf(stderr, "%s: %ld/%ld (%d%%) %s, %s\n", label_.c_str(), done, total_, percent, speed, detail.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (terminal_ && shown_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  shown_ = false;
}

}  // namespace surge::cli
