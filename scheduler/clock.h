#pragma once
// Time for the scheduler comes from an injected clock, so lease expiry, backoff and ETA are
// tested with a manual clock instead of sleeps.
#include <chrono>
#include <cstdint>

namespace tessera::scheduler {

class Clock {
 public:
  virtual ~Clock() = default;
  // Milliseconds since the Unix epoch. Persisted lease deadlines use this scale, so a restarted
  // master keeps honouring leases granted before it died.
  virtual int64_t nowMs() const = 0;
};

class SystemClock final : public Clock {
 public:
  int64_t nowMs() const override {
    using namespace std::chrono;
    return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
  }
};

}  // namespace tessera::scheduler
