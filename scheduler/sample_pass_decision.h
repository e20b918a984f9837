#pragma once
// Farm-level adaptive sampling: whether a tile gets another sample pass, decided only from the
// statistics its workers uploaded and the job's target, so that the task graph a job ends with
// is the same for any number of workers and any arrival order.
//
// Schedule: a tile's passes are contiguous ranges of sample indices from 0; the first is the
// job's samples_per_pixel n. With the tile's combined estimate e above the target E, the next
// pass continues the sequence to a total of n * 2^k samples, the smallest k that the estimate
// predicts is enough (e falls as 1 / samples), but at most 4x the samples so far, since an
// estimate from few samples is itself noisy; the total is clipped to the job's cap. Totals that
// are powers of two keep the sampler's Owen-scrambled Sobol' prefixes fully stratified.
#include <cstdint>
#include <optional>
#include <vector>

namespace tessera::scheduler {

// What a job asks for (JobSpec.adaptive).
struct AdaptiveTarget {
  double targetError = 0;           // relMSE estimate a tile must reach; > 0
  uint32_t maxSamplesPerPixel = 0;  // total samples of a tile's pixels never exceed this
};

// One finished pass of a tile: sample indices [sampleStart, sampleEnd) and its uploaded estimate.
struct PassStatistics {
  uint32_t sampleStart = 0, sampleEnd = 0;
  double relativeError = 0;
};

struct SamplePass {
  uint32_t sampleStart = 0, sampleEnd = 0;
  bool operator==(const SamplePass&) const = default;
};

// The most a pass may multiply a tile's samples by.
inline constexpr uint32_t kMaxPassGrowth = 4;

// The estimate of the passes merged with weights by sample count: a pixel's merged mean has
// variance sum n_p^2 var_p / N^2, so the tile's estimate combines the same way,
// sum n_p^2 e_p / N^2. Throws std::invalid_argument unless the passes (any order) tile [0, N).
double combinedRelativeError(std::vector<PassStatistics> passes);

// The next pass of a tile, or none when its combined estimate meets the target or its samples
// reached the cap. Throws std::invalid_argument for passes that do not tile [0, N) or a target
// that is not finite and positive.
std::optional<SamplePass> nextSamplePass(std::vector<PassStatistics> passes,
                                         const AdaptiveTarget& target);

}  // namespace tessera::scheduler
