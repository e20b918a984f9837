#pragma once
// A pixel's camera rays for a run of consecutive samples, made and traced together: the rays go
// to Embree as one packet (PreparedFrame::intersectCoherent) and each sample keeps the sampler
// state its path goes on from. Sample j's ray, first hit and sampler state are those it has when
// rendered alone, so a pixel's bits do not depend on which run its samples fall in (a sample
// pass, an adaptive step, a partial last run).
#include <array>
#include <cstdint>
#include <optional>

#include "renderer/embree_scene.h"
#include "renderer/prepared_frame.h"
#include "renderer/sampler.h"
#include "renderer/textures/ray_differentials.h"

namespace tessera {

class CameraRayBatch {
 public:
  static constexpr uint32_t kMaxSamples = kMaxPacketRays;

  // One batch serves many pixels of `frame` in turn (made once per block of pixels: its arrays
  // are not cleared per pixel).
  explicit CameraRayBatch(const PreparedFrame& frame);

  // Makes and traces samples [first, first + count) of pixel (x, y), count in [1, kMaxSamples];
  // `pixel` is the pixel's sampler.
  void trace(int x, int y, const PixelSampler& pixel, uint32_t first, uint32_t count);

  uint32_t size() const { return count_; }
  const Ray& ray(uint32_t i) const { return rays_[i]; }
  const std::optional<SurfaceHit>& hit(uint32_t i) const { return hits_[i]; }
  // Sample i's sampler, past the camera's dimensions (pixel position, lens, time).
  PixelSampler& sampler(uint32_t i) { return *samplers_[i]; }
  // Sample i's ray differentials (made only when the frame has surface detail).
  const std::optional<textures::RayDifferential>& differential(uint32_t i) const {
    return differentials_[i];
  }

 private:
  const PreparedFrame& frame_;
  bool lens_, time_, wantDifferentials_;
  float footprintScale_;
  uint32_t count_ = 0;
  std::array<Ray, kMaxSamples> rays_;
  std::array<std::optional<SurfaceHit>, kMaxSamples> hits_;
  std::array<std::optional<PixelSampler>, kMaxSamples> samplers_;  // copies of the pixel's
  std::array<std::optional<textures::RayDifferential>, kMaxSamples> differentials_;
};

}  // namespace tessera
