#pragma once
// What the master's services count as they run: bytes in and out and the time each frame's
// assembly took. Bumped from any thread without a metrics library; /metrics reads a snapshot.
// The scheduler keeps its own counts (scheduler/scheduler_counters.h).
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

namespace tessera::node {

class FarmMetrics {
 public:
  // Upper bounds (seconds) of the assembly histogram's buckets; +Inf follows.
  static constexpr std::array<double, 10> kAssemblyBuckets{0.01, 0.05, 0.1, 0.25, 0.5,
                                                           1,    2.5,  5,   10,   30};

  struct Histogram {
    std::array<uint64_t, kAssemblyBuckets.size()> cumulative{};  // samples <= each bound
    uint64_t count = 0;
    double sum = 0;
  };
  struct Snapshot {
    uint64_t tileBytesUploaded = 0;   // UploadResult chunks received
    uint64_t assetBytesUploaded = 0;  // UploadAsset chunks received
    uint64_t outputBytesFetched = 0;  // FetchOutput chunks sent
    Histogram assemblySeconds;
  };

  void tileBytesUploaded(uint64_t bytes) { tileBytes_ += bytes; }
  void assetBytesUploaded(uint64_t bytes) { assetBytes_ += bytes; }
  void outputBytesFetched(uint64_t bytes) { fetchedBytes_ += bytes; }
  void frameAssembled(double seconds);

  Snapshot snapshot() const;

 private:
  std::atomic<uint64_t> tileBytes_{0}, assetBytes_{0}, fetchedBytes_{0};
  mutable std::mutex histogramMutex_;  // a frame is assembled every few seconds at most
  Histogram assembly_;
};

}  // namespace tessera::node
