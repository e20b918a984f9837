#pragma once
// A job as the scheduler keeps it: the validated spec plus everything resolved from it.
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/v1/farm.pb.h"

namespace tessera::scheduler {

struct JobRecord {
  std::string id;                    // "j-<seq>"
  int64_t seq = 0;                   // submission order
  v1::JobSpec spec;                  // effective spec: scene with the overrides applied
  int frameStart = 0, frameEnd = 0;  // lowest and highest frame
  int width = 0, height = 0, tileSize = 64;
  uint32_t samplesPerPixel = 16;
  uint32_t priority = 1;  // fair-share weight
  int maxAttempts = 4;
  std::vector<std::string> channels;  // every tile must carry exactly these, in order
  v1::JobState state = v1::JOB_QUEUED;
  std::string error;
  int64_t submittedMs = 0;
  // Frames grouped by the radiosity solve they share (empty: no farm radiosity). Only read when
  // the graph is built; afterwards the solves' gate tasks carry it.
  std::vector<std::vector<int>> radiositySolves;

  // Frames in render order: the spec's explicit list (job resolution always fills it), else the
  // range frameStart..frameEnd.
  std::vector<int> frameList() const {
    if (spec.frames_size() > 0) return {spec.frames().begin(), spec.frames().end()};
    std::vector<int> frames;
    // Counted in 64 bits: with frameEnd == INT_MAX an int counter would wrap.
    for (int64_t frame = frameStart; frame <= frameEnd; ++frame)
      frames.push_back(static_cast<int>(frame));
    return frames;
  }
  int frameCount() const {
    return spec.frames_size() > 0 ? spec.frames_size() : frameEnd - frameStart + 1;
  }
};

}  // namespace tessera::scheduler
