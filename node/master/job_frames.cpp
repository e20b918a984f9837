#include "node/master/job_frames.h"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_map>

#include "node/common/invalid_job.h"

namespace tessera::node {

std::vector<int> resolveJobFrames(const v1::JobSpec& spec, const v1::Timeline& timeline,
                                  int maxFrames) {
  if (spec.frames_size() > 0) {
    if (spec.has_frame_start() || spec.has_frame_end())
      throw InvalidJob("spec.frames", "give either frames or frame_start/frame_end, not both");
    if (spec.frames_size() > maxFrames)
      throw InvalidJob("spec.frames",
                       fmt::format("{} frames, the limit is {}", spec.frames_size(), maxFrames));
    std::unordered_map<int, int> indexOf;
    for (int i = 0; i < spec.frames_size(); ++i) {
      const auto [it, inserted] = indexOf.emplace(spec.frames(i), i);
      if (!inserted)
        throw InvalidJob(
            fmt::format("spec.frames[{}]", i),
            fmt::format("frame {} is already spec.frames[{}]", spec.frames(i), it->second));
    }
    return {spec.frames().begin(), spec.frames().end()};
  }
  int first = 0, last = 0;
  if (spec.has_frame_start()) {
    first = spec.frame_start();
    last = spec.has_frame_end() ? spec.frame_end() : first;
  } else if (spec.has_frame_end()) {
    throw InvalidJob("spec.frame_start", "is required when frame_end is given");
  } else {
    first = timeline.frame_start();
    last = std::max(timeline.frame_end(), first);
  }
  if (last < first)
    throw InvalidJob("spec.frame_end", fmt::format("{} is before frame_start {}", last, first));
  if (static_cast<int64_t>(last) - first + 1 > maxFrames)
    throw InvalidJob("spec.frame_end", fmt::format("more than {} frames", maxFrames));
  std::vector<int> frames;
  for (int64_t frame = first; frame <= last; ++frame) frames.push_back(static_cast<int>(frame));
  return frames;
}

}  // namespace tessera::node
