#pragma once
// A small job for scheduler tests: 100 x 70 pixels in 32-pixel tiles (4 x 3 tiles, the last
// row and column clipped), over `frames` frames.
#include "scheduler/job_record.h"

namespace tessera::scheduler::testing {

inline JobRecord smallJob(int frames = 1, uint32_t priority = 1, int maxAttempts = 3) {
  JobRecord job;
  job.spec.set_name("small");
  job.spec.set_output_pattern("out/shot.####.exr");
  job.frameStart = 1;
  job.frameEnd = frames;
  job.width = 100;
  job.height = 70;
  job.tileSize = 32;
  job.samplesPerPixel = 4;
  job.priority = priority;
  job.maxAttempts = maxAttempts;
  job.channels = {"R", "G", "B", "A"};
  return job;
}

}  // namespace tessera::scheduler::testing
