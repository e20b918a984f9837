#pragma once
// Counters a render reports (for logs, benchmarks and the farm's task results).
#include <atomic>
#include <cstdint>

namespace tessera {

struct RenderStats {
  std::atomic<uint64_t> cameraRays{0};
  std::atomic<uint64_t> shadowRays{0};
  std::atomic<uint64_t> bounceRays{0};
  std::atomic<uint64_t> samples{0};
  std::atomic<uint64_t> nonFiniteSamples{0};  // counted, reported and dropped
};

}  // namespace tessera
