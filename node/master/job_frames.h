#pragma once
// Which frames a job renders: the spec's explicit list, its frame_start/frame_end range, or the
// scene's timeline, checked against the farm's frame limit.
#include <vector>

#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// Frames in render order. Throws InvalidJob naming the field (spec.frames[3], spec.frame_end).
std::vector<int> resolveJobFrames(const v1::JobSpec& spec, const v1::Timeline& timeline,
                                  int maxFrames);

}  // namespace tessera::node
