#pragma once
// A clock that moves only when told to: tests and the capacity benchmark drive time by hand.
#include <atomic>

#include "scheduler/clock.h"

namespace tessera::scheduler {

class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t startMs = 1'000'000) : nowMs_(startMs) {}
  int64_t nowMs() const override { return nowMs_.load(); }
  void advanceMs(int64_t deltaMs) { nowMs_ += deltaMs; }

 private:
  std::atomic<int64_t> nowMs_;
};

}  // namespace tessera::scheduler
