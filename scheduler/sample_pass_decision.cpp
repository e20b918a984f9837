#include "scheduler/sample_pass_decision.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tessera::scheduler {
namespace {

// Sorts the passes and returns their total, checking that they are contiguous from 0.
uint32_t contiguousTotal(std::vector<PassStatistics>& passes) {
  if (passes.empty()) throw std::invalid_argument("sample passes: none given");
  std::sort(passes.begin(), passes.end(), [](const PassStatistics& a, const PassStatistics& b) {
    return a.sampleStart < b.sampleStart;
  });
  uint32_t next = 0;
  for (const PassStatistics& pass : passes) {
    if (pass.sampleStart != next || pass.sampleEnd <= pass.sampleStart)
      throw std::invalid_argument(
          fmt::format("sample passes: [{}, {}) does not continue at sample {}", pass.sampleStart,
                      pass.sampleEnd, next));
    if (!std::isfinite(pass.relativeError) || pass.relativeError < 0)
      throw std::invalid_argument(fmt::format(
          "sample passes: relative error {} is not a finite value >= 0", pass.relativeError));
    next = pass.sampleEnd;
  }
  return next;
}

}  // namespace

double combinedRelativeError(std::vector<PassStatistics> passes) {
  const double total = contiguousTotal(passes);
  double sum = 0;
  for (const PassStatistics& pass : passes) {
    const double n = pass.sampleEnd - pass.sampleStart;
    sum += n * n * pass.relativeError;
  }
  return sum / (total * total);
}

std::optional<SamplePass> nextSamplePass(std::vector<PassStatistics> passes,
                                         const AdaptiveTarget& target) {
  if (!std::isfinite(target.targetError) || target.targetError <= 0)
    throw std::invalid_argument(
        fmt::format("target_error: {} is not a finite value > 0", target.targetError));
  const uint32_t total = contiguousTotal(passes);
  const double error = combinedRelativeError(passes);
  if (error <= target.targetError || total >= target.maxSamplesPerPixel) return std::nullopt;
  // Samples the estimate predicts are enough; doubled until reached, at most kMaxPassGrowth x.
  const double needed = total * (error / target.targetError);
  uint64_t next = 2 * static_cast<uint64_t>(total);
  while (static_cast<double>(next) < needed && next < uint64_t{kMaxPassGrowth} * total) next *= 2;
  next = std::min<uint64_t>(next, target.maxSamplesPerPixel);
  return SamplePass{total, static_cast<uint32_t>(next)};
}

}  // namespace tessera::scheduler
