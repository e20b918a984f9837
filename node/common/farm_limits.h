#pragma once
// What the master accepts. Anything beyond is refused with INVALID_ARGUMENT naming the field, so
// one bad submission cannot make the master allocate or schedule without bound.
#include <cstdint>

#include "renderer/render_limits.h"

namespace tessera::node {

struct FarmLimits {
  RenderLimits render;                     // the same limits `tessera render --in-process` obeys
  uint64_t maxSceneBytes = 64ull << 20;    // serialized scene
  uint64_t maxUploadBytes = 256ull << 20;  // one tile's EXR
  uint32_t maxChunkBytes = 1u << 20;       // one UploadResult/GetAsset message's data
};

// gRPC's default message limit is 4 MiB; chunks stay a quarter of it.
inline constexpr uint32_t kChunkBytes = 1u << 20;

}  // namespace tessera::node
