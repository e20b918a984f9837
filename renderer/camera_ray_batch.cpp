#include "renderer/camera_ray_batch.h"

#include <cmath>
#include <span>

namespace tessera {

CameraRayBatch::CameraRayBatch(const PreparedFrame& frame)
    : frame_(frame),
      lens_(frame.camera().hasLens()),
      time_(frame.plan().movingObjects > 0 || frame.camera().moves()),
      wantDifferentials_(frame.hasSurfaceDetail()),
      // Texture footprints shrink with the samples that share the pixel (1 / sqrt(n), as pbrt);
      // a sample pass keeps the scene's n, so that every pass of a pixel filters alike.
      footprintScale_(1.0f / std::sqrt(static_cast<float>(frame.settings().samplesPerPixel))) {}

void CameraRayBatch::trace(int x, int y, const PixelSampler& pixel, uint32_t first,
                           uint32_t count) {
  const Camera& camera = frame_.camera();
  count_ = count;
  for (uint32_t i = 0; i < count; ++i) {
    // The camera's dimensions in the order a sample rendered alone draws them.
    PixelSampler& sampler = samplers_[i].emplace(pixel);
    sampler.startSample(first + i);
    const Vec2 pos = sampler.pixelPosition();
    const Vec2 lensSample = lens_ ? sampler.next2D() : Vec2(0.5f, 0.5f);
    const float timeSample = time_ ? sampler.next1D() : 0.0f;
    const float filmX = x + pos.x, filmY = y + pos.y;
    rays_[i] = camera.generateRay(filmX, filmY, lensSample, timeSample);
    if (wantDifferentials_)
      differentials_[i] = camera.rayDifferential(filmX, filmY, timeSample).scaled(footprintScale_);
  }
  frame_.intersectCoherent(std::span(rays_.data(), count), std::span(hits_.data(), count));
}

}  // namespace tessera
