#pragma once
/// @file progress.h
/// Progress of a long loop on stderr: a self-updating line when stderr is a terminal,
/// otherwise a plain line every few seconds (nothing at all for short runs).

#include <chrono>
#include <string>

namespace surge::cli {

class Progress {
 public:
  /// `label` prefixes every line; `total` is the number of units of work.
  Progress(std::string label, long total);
  /// Reports that `done` units are finished; `detail` is appended (e.g. the last step time).
  void update(long done, const std::string& detail);
  /// Ends the report (clears the terminal line).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  long total_;
  bool terminal_;
  bool shown_ = false;
  Clock::time_point start_;
  Clock::time_point last_;
};

}  // namespace surge::cli
