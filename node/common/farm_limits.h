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
  // Frame numbers, shutter times and names a job may carry; beyond them arithmetic overflows
  // or a file cannot be created, so they are refused at submit.
  int maxFrameNumber = 9'999'999;
  double maxShutterSeconds = 3600;
  uint32_t maxJobNameBytes = 1024;
  // One output path component; temporary names add about 40 bytes to it below NAME_MAX (255).
  uint32_t maxFileNameBytes = 200;
  // Bytes of uploads the master holds in memory at once, across all workers.
  uint64_t maxInFlightUploadBytes = 512ull << 20;
  // Jobs in one ListJobs answer.
  uint32_t maxJobsPerPage = 500;
  // Files clients upload for their jobs: one file, and the master's whole asset store.
  uint64_t maxAssetBytes = 1ull << 30;
  uint64_t maxAssetStoreBytes = 64ull << 30;
};

// The largest gRPC message either side accepts: a whole scene plus room for the rest of the
// request, so that a scene under maxSceneBytes is never refused by the transport first.
inline int maxMessageBytes(const FarmLimits& limits) {
  return static_cast<int>(limits.maxSceneBytes + (1u << 20));
}

// gRPC's default message limit is 4 MiB; chunks stay a quarter of it.
inline constexpr uint32_t kChunkBytes = 1u << 20;

}  // namespace tessera::node
