#pragma once
// The limits every render obeys, in-process and on the farm alike: one check, so a value the
// local renderer accepts is never refused later by the master (or the other way round).
#include <cstdint>
#include <optional>
#include <string>

#include "tessera/v1/scene.pb.h"

namespace tessera {

struct RenderLimits {
  uint32_t maxWidth = 16384;
  uint32_t maxHeight = 16384;
  uint32_t maxSamplesPerPixel = 65536;
  uint32_t minTileSize = 8;
  uint32_t maxTileSize = 1024;
  int64_t maxFrames = 100'000;
  uint64_t maxTilesPerJob = 1'000'000;
};

// The field that breaks a limit and what was expected of it.
struct LimitViolation {
  std::string field;  // path below `fieldPrefix`, e.g. "scene.camera.width"
  std::string message;
};

// Checks the scene's resolution, samples and tile size, and the frame range [frameStart,
// frameEnd] (inclusive), against `limits`. Field paths start with `fieldPrefix`.
std::optional<LimitViolation> findLimitViolation(const v1::Scene& scene, int64_t frameStart,
                                                 int64_t frameEnd, const RenderLimits& limits,
                                                 const std::string& fieldPrefix);

}  // namespace tessera
