#pragma once
// The pause between retries of a failing call: doubling from `first` up to `limit`, back to
// `first` once a call succeeded, and cut short when the worker is asked to stop.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace tessera::node {

class RetryPause {
 public:
  RetryPause(std::chrono::milliseconds first, std::chrono::milliseconds limit)
      : first_(first), limit_(limit), next_(first) {}

  std::chrono::milliseconds peek() const { return next_; }
  void reset() { next_ = first_; }
  // Waits the current pause (or until `stop`), then doubles it.
  void sleep(const std::atomic<bool>& stop) {
    const auto until = std::chrono::steady_clock::now() + next_;
    while (!stop && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(
          std::min<std::chrono::milliseconds>(next_, std::chrono::milliseconds(20)));
    next_ = std::min(next_ * 2, limit_);
  }

 private:
  std::chrono::milliseconds first_, limit_, next_;
};

}  // namespace tessera::node
