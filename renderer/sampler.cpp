#include "renderer/sampler.h"

#include "renderer/util/hash.h"

namespace tessera {

PixelSampler::PixelSampler(uint64_t seed, int frame, int pixelX, int pixelY, uint32_t grid)
    : pixelKey_(hashValues(seed, static_cast<uint64_t>(static_cast<int64_t>(frame)),
                           static_cast<uint64_t>(pixelX), static_cast<uint64_t>(pixelY))),
      grid_(grid < 1 ? 1 : grid),
      cells_(grid_ * grid_) {}

void PixelSampler::startSample(uint32_t index) {
  index_ = index;
  dimension_ = 1;
}

uint32_t PixelSampler::cellOf(uint32_t sampleIndex, uint32_t dimension) const {
  uint32_t set = sampleIndex / cells_;
  uint32_t code = sampleIndex % cells_;
  if (dimension == 0) return code;  // the pixel area: sample j takes cell j
  return permuteIndex(code, cells_, hashValues(pixelKey_, set, dimension, 0x5eedULL));
}

float PixelSampler::jitter(uint32_t sampleIndex, uint32_t dimension, uint32_t axis) const {
  return hashToUnitFloat(hashValues(pixelKey_, sampleIndex, dimension, axis));
}

Vec2 PixelSampler::pixelPosition() const {
  uint32_t cell = cellOf(index_, 0);
  float g = static_cast<float>(grid_);
  return Vec2((static_cast<float>(cell % grid_) + jitter(index_, 0, 0)) / g,
              (static_cast<float>(cell / grid_) + jitter(index_, 0, 1)) / g);
}

float PixelSampler::next1D() {
  uint32_t d = dimension_++;
  uint32_t cell = cellOf(index_, d);
  float v = (static_cast<float>(cell) + jitter(index_, d, 0)) / static_cast<float>(cells_);
  return v < 1.0f ? v : 0x1.fffffep-1f;
}

Vec2 PixelSampler::next2D() {
  uint32_t d = dimension_++;
  uint32_t cell = cellOf(index_, d);
  float g = static_cast<float>(grid_);
  Vec2 v((static_cast<float>(cell % grid_) + jitter(index_, d, 0)) / g,
         (static_cast<float>(cell / grid_) + jitter(index_, d, 1)) / g);
  v.x = v.x < 1.0f ? v.x : 0x1.fffffep-1f;
  v.y = v.y < 1.0f ? v.y : 0x1.fffffep-1f;
  return v;
}

}  // namespace tessera
