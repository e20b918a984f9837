#include "scheduler/sample_pass_merge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tessera::scheduler {
namespace {

enum class Rule { Mean, Normal, Depth, Count, Variance };

Rule ruleOf(const std::string& channel) {
  if (channel == "Z") return Rule::Depth;
  if (channel == "samples.Y") return Rule::Count;
  if (channel.starts_with("variance.")) return Rule::Variance;
  if (channel.starts_with("N.")) return Rule::Normal;
  return Rule::Mean;
}

}  // namespace

ImageBuffer mergeSamplePasses(const std::vector<TilePass>& passes) {
  if (passes.empty()) throw std::invalid_argument("merging sample passes: none given");
  const ImageBuffer& first = *passes.front().image;
  double total = 0;
  for (const TilePass& pass : passes) {
    if (pass.samples == 0)
      throw std::invalid_argument("merging sample passes: a pass of 0 samples");
    if (pass.image->width != first.width || pass.image->height != first.height ||
        pass.image->channels != first.channels)
      throw std::invalid_argument("merging sample passes: passes differ in size or channels");
    total += pass.samples;
  }
  if (passes.size() == 1) return first;
  ImageBuffer merged(first.width, first.height, first.channels);
  const size_t channels = first.channelCount();
  std::vector<Rule> rules;
  for (const auto& name : first.channels) rules.push_back(ruleOf(name));
  const size_t pixels = static_cast<size_t>(first.width) * first.height;
  for (size_t p = 0; p < pixels; ++p) {
    for (size_t c = 0; c < channels; ++c) {
      const size_t i = p * channels + c;
      double value = 0;
      switch (rules[c]) {
        case Rule::Mean:
        case Rule::Normal:
          for (const TilePass& pass : passes) value += pass.samples * double(pass.image->pixels[i]);
          value /= total;
          break;
        case Rule::Count:
          for (const TilePass& pass : passes) value += pass.image->pixels[i];
          break;
        case Rule::Variance:
          for (const TilePass& pass : passes)
            value += double(pass.samples) * pass.samples * pass.image->pixels[i];
          value /= total * total;
          break;
        case Rule::Depth:
          for (const TilePass& pass : passes) {
            const double z = pass.image->pixels[i];
            if (z != 0 && (value == 0 || z < value)) value = z;
          }
          break;
      }
      merged.pixels[i] = static_cast<float>(value);
    }
    // The normal's components are consecutive N.X, N.Y, N.Z: renormalise the merged vector.
    for (size_t c = 0; c + 2 < channels; ++c) {
      if (first.channels[c] != "N.X") continue;
      float* n = &merged.pixels[p * channels + c];
      const double length =
          std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
      if (length > 0)
        for (int k = 0; k < 3; ++k) n[k] = static_cast<float>(n[k] / length);
    }
  }
  return merged;
}

}  // namespace tessera::scheduler
