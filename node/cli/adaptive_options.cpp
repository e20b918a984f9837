#include "node/cli/adaptive_options.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "renderer/render_limits.h"
#include "scheduler/sample_pass_decision.h"

namespace tessera::node {

void addAdaptiveFlags(CLI::App& cmd, AdaptiveOptions& options) {
  cmd.add_option("--target-error", options.targetError,
                 "Farm-level adaptive sampling: tiles whose estimated relMSE (as `tessera "
                 "compare` measures it) is above this get further sample passes");
  cmd.add_option("--adaptive-max-spp", options.maxSamplesPerPixel,
                 "With --target-error: most samples per pixel a tile reaches over its passes "
                 "(default 16 x spp)");
}

std::optional<v1::AdaptiveSampling> adaptiveSampling(const AdaptiveOptions& options) {
  if (!options.targetError) {
    if (options.maxSamplesPerPixel)
      throw std::invalid_argument("--adaptive-max-spp: needs --target-error");
    return std::nullopt;
  }
  if (!std::isfinite(*options.targetError) || *options.targetError <= 0)
    throw std::invalid_argument(
        fmt::format("--target-error: {} must be a finite number > 0", *options.targetError));
  v1::AdaptiveSampling adaptive;
  adaptive.set_target_error(*options.targetError);
  if (options.maxSamplesPerPixel) {
    if (*options.maxSamplesPerPixel == 0)
      throw std::invalid_argument("--adaptive-max-spp: must be at least 1");
    adaptive.set_max_samples_per_pixel(*options.maxSamplesPerPixel);
  }
  return adaptive;
}

std::string describeAdaptiveSampling(const v1::AdaptiveSampling& adaptive,
                                     uint32_t samplesPerPixel) {
  const uint32_t cap = adaptive.max_samples_per_pixel()
                           ? adaptive.max_samples_per_pixel()
                           : static_cast<uint32_t>(std::min<uint64_t>(
                                 16ull * samplesPerPixel, RenderLimits{}.maxSamplesPerPixel));
  int passes = 0;
  for (uint64_t total = samplesPerPixel; total < cap; total *= 2) ++passes;
  return fmt::format(
      "adaptive sampling: every tile first takes {} samples per pixel; a tile whose estimated "
      "relMSE (mean over its pixels and RGB of var(mean) / (r^2 + 0.01), r the mean of "
      "the 3x3 pixel means: what `tessera compare` measures against a converged reference) is "
      "above {} gets another pass that "
      "continues its samples, to the next power-of-two multiple the estimate predicts (at most "
      "{}x the samples so far), until the estimate meets the target or the tile has {} samples "
      "per pixel (at most {} extra passes); passes are merged by sample count",
      samplesPerPixel, adaptive.target_error(), scheduler::kMaxPassGrowth, cap, passes);
}

}  // namespace tessera::node
