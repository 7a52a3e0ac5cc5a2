#pragma once
// A test helper: lets `parties` threads wait for each other, giving up after a timeout so
// a test that needs concurrency fails instead of hanging when it does not get it.

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace surge::testing {

class Rendezvous {
 public:
  explicit Rendezvous(int parties) : waiting_(parties) {}

  /// True if every party arrived within `timeout`.
  bool arriveAndWait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (--waiting_ == 0) {
      arrived_.notify_all();
      return true;
    }
    return arrived_.wait_for(lock, timeout, [&] { return waiting_ <= 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  int waiting_;
};

}  // namespace surge::testing
