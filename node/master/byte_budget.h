#pragma once
// A global cap on bytes held in memory at once (uploads in flight across all workers): a call
// reserves its size before it reads, waits a bounded time for room, and gives it back when done.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace tessera::node {

class ByteBudget {
 public:
  explicit ByteBudget(uint64_t capacity) : capacity_(capacity) {}

  // Reserves `bytes` (at most the capacity), waiting up to `wait`. False: no room in time.
  bool acquire(uint64_t bytes, std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    if (bytes > capacity_) return false;
    if (!room_.wait_for(lock, wait, [&] { return used_ + bytes <= capacity_; })) return false;
    used_ += bytes;
    peak_ = std::max(peak_, used_);
    return true;
  }
  void release(uint64_t bytes) {
    {
      std::lock_guard lock(mutex_);
      used_ -= std::min(bytes, used_);
    }
    room_.notify_all();
  }

  uint64_t capacity() const { return capacity_; }
  uint64_t peak() const {
    std::lock_guard lock(mutex_);
    return peak_;
  }

  // Holds a reservation for a scope.
  class Hold {
   public:
    Hold(ByteBudget& budget, uint64_t bytes) : budget_(budget), bytes_(bytes) {}
    ~Hold() { budget_.release(bytes_); }
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

   private:
    ByteBudget& budget_;
    uint64_t bytes_;
  };

 private:
  const uint64_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable room_;
  uint64_t used_ = 0, peak_ = 0;
};

}  // namespace tessera::node
