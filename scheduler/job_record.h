#pragma once
// A job as the scheduler keeps it: the validated spec plus everything resolved from it.
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/v1/farm.pb.h"

namespace tessera::scheduler {

struct JobRecord {
  std::string id;    // "j-<seq>"
  int64_t seq = 0;   // submission order
  v1::JobSpec spec;  // effective spec: scene with the overrides applied
  int frameStart = 0, frameEnd = 0;
  int width = 0, height = 0, tileSize = 64;
  uint32_t samplesPerPixel = 16;
  uint32_t priority = 1;  // fair-share weight
  int maxAttempts = 4;
  std::vector<std::string> channels;  // every tile must carry exactly these, in order
  v1::JobState state = v1::JOB_QUEUED;
  std::string error;
  int64_t submittedMs = 0;

  int frameCount() const { return frameEnd - frameStart + 1; }
};

}  // namespace tessera::scheduler
