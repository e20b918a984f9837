#pragma once
// Sample points: Owen-scrambled Sobol' pairs, shuffled per dimension (Burley 2020, "Practical
// Hash-based Owen Scrambling"; pbrt-v4's and Cycles' samplers are of this family). Each 1-D or
// 2-D dimension of a pixel's samples is a (0,2)-sequence in base 2 after nested uniform
// scrambling: every power-of-two prefix, and every aligned block of one, is stratified in all
// elementary intervals (for 16 samples: the 4 x 4 cells, the 16 x 1 and the 1 x 16 strips), so
// error keeps falling faster than 1 / N as samples are added instead of levelling at the size of
// one jittered set. Each dimension shuffles the sample order with its own scramble of the index,
// so dimensions are not correlated. All values are pure functions of (seed, frame, pixel,
// sample index, dimension).
#include <cstdint>

#include "renderer/util/math.h"

namespace tessera {

class PixelSampler {
 public:
  // `grid`: a pixel's samples come in sets of grid x grid (the step of adaptive sampling).
  PixelSampler(uint64_t seed, int frame, int pixelX, int pixelY, uint32_t grid);

  uint32_t samplesPerSet() const { return cells_; }
  // Begins sample `index` of this pixel; dimensions restart from the first.
  void startSample(uint32_t index);
  // The position of this sample inside the pixel, in [0, 1)^2 (dimension 0).
  Vec2 pixelPosition() const;
  // The next dimension's value, in [0, 1) (or [0, 1)^2).
  float next1D();
  Vec2 next2D();

  // Keeps the dimensions' seeds that `other`, a copy of this pixel's sampler that drew further
  // (a sample traced in a camera-ray batch), has hashed: later copies then start with them. The
  // seeds are functions of the pixel and the dimension, so no value changes; another pixel's
  // sampler is ignored.
  void adoptSeeds(const PixelSampler& other);

  // Dimension `dimension` of sample `sampleIndex`, for tests (dimension 0 is the pixel).
  Vec2 point2D(uint32_t sampleIndex, uint32_t dimension) const;
  float point1D(uint32_t sampleIndex, uint32_t dimension) const;

 private:
  // The seed of `dimension`, hashed once per pixel for the first kSeedsKept dimensions (every
  // sample of the pixel draws the same dimensions again; copies hand theirs back by adoptSeeds).
  uint32_t seedOf(uint32_t dimension);

  static constexpr uint32_t kSeedsKept = 64;
  uint64_t pixelKey_;
  uint32_t cells_;
  uint32_t reversedIndex_ = 0;  // the sample's index, bit-reversed: every dimension starts from it
  uint32_t dimension_ = 1;
  uint32_t seedsKnown_ = 1;  // seeds_[0, seedsKnown_) are the dimensions' seeds (0: the pixel's)
  uint32_t seeds_[kSeedsKept];
};

}  // namespace tessera
