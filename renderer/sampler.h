#pragma once
// Cook's jittered, code-assigned sampling. A pixel's samples come in sets of grid x grid; in a
// set, sample j takes cell j of the pixel's grid (one sample per subarea, jittered within it),
// and for every other dimension (lens, time, light zone, gloss direction...) the cells are
// assigned by an independent permutation keyed by (seed, frame, pixel, set, dimension): every
// dimension is stratified and no two are correlated. All values are pure functions of
// (seed, frame, pixel, sample index, dimension).
#include <cstdint>

#include "renderer/util/math.h"

namespace tessera {

class PixelSampler {
 public:
  PixelSampler(uint64_t seed, int frame, int pixelX, int pixelY, uint32_t grid);

  uint32_t samplesPerSet() const { return cells_; }
  // Begins sample `index` of this pixel; dimensions restart from the first.
  void startSample(uint32_t index);
  // The jittered position of this sample inside the pixel, in [0, 1)^2 (dimension 0).
  Vec2 pixelPosition() const;
  // The next stratified value (1-D: grid^2 strata; 2-D: the grid x grid cells).
  float next1D();
  Vec2 next2D();

  // The raw per-dimension pieces, exposed for tests.
  uint32_t cellOf(uint32_t sampleIndex, uint32_t dimension) const;
  float jitter(uint32_t sampleIndex, uint32_t dimension, uint32_t axis) const;

 private:
  uint64_t pixelKey_;
  uint32_t grid_;
  uint32_t cells_;
  uint32_t index_ = 0;
  uint32_t dimension_ = 1;
};

}  // namespace tessera
