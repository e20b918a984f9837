#include "renderer/camera_ray_batch.h"

#include <span>
#include <utility>

namespace tessera {
namespace {

template <size_t... I>
std::array<PixelSampler, sizeof...(I)> copiesOf(const PixelSampler& s, std::index_sequence<I...>) {
  return {((void)I, s)...};
}

}  // namespace

CameraRayBatch::CameraRayBatch(const PreparedFrame& frame, int x, int y, const PixelSampler& pixel,
                               float footprintScale)
    : frame_(frame),
      x_(x),
      y_(y),
      footprintScale_(footprintScale),
      lens_(frame.camera().hasLens()),
      time_(frame.plan().movingObjects > 0 || frame.camera().moves()),
      wantDifferentials_(frame.hasSurfaceDetail()),
      samplers_(copiesOf(pixel, std::make_index_sequence<kMaxSamples>())) {}

void CameraRayBatch::trace(uint32_t first, uint32_t count) {
  const Camera& camera = frame_.camera();
  count_ = count;
  for (uint32_t i = 0; i < count; ++i) {
    // The camera's dimensions in the order a sample rendered alone draws them.
    PixelSampler& sampler = samplers_[i];
    sampler.startSample(first + i);
    const Vec2 pos = sampler.pixelPosition();
    const Vec2 lensSample = lens_ ? sampler.next2D() : Vec2(0.5f, 0.5f);
    const float timeSample = time_ ? sampler.next1D() : 0.0f;
    const float filmX = x_ + pos.x, filmY = y_ + pos.y;
    rays_[i] = camera.generateRay(filmX, filmY, lensSample, timeSample);
    if (wantDifferentials_)
      differentials_[i] = camera.rayDifferential(filmX, filmY, timeSample).scaled(footprintScale_);
  }
  frame_.intersectCoherent(std::span(rays_.data(), count), std::span(hits_.data(), count));
}

}  // namespace tessera
