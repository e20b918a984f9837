#include "renderer/render_limits.h"

#include <fmt/format.h>

#include "renderer/scene_loader.h"

namespace tessera {
namespace {

uint64_t tilesAcross(uint64_t pixels, uint64_t tileSize) {
  return (pixels + tileSize - 1) / tileSize;
}

}  // namespace

std::optional<LimitViolation> findLimitViolation(const v1::Scene& scene, int64_t frameStart,
                                                 int64_t frameEnd, const RenderLimits& limits,
                                                 const std::string& fieldPrefix) {
  const auto outside = [&](const std::string& field, auto value, auto low, auto high) {
    return LimitViolation{fieldPrefix + field,
                          fmt::format("{} is outside [{}, {}]", value, low, high)};
  };
  const auto& camera = scene.camera();
  if (camera.width() < 1 || camera.width() > limits.maxWidth)
    return outside("camera.width", camera.width(), 1, limits.maxWidth);
  if (camera.height() < 1 || camera.height() > limits.maxHeight)
    return outside("camera.height", camera.height(), 1, limits.maxHeight);
  const EffectiveSettings settings = effectiveSettings(scene);
  if (settings.samplesPerPixel < 1 || settings.samplesPerPixel > limits.maxSamplesPerPixel)
    return outside("render.samples_per_pixel", settings.samplesPerPixel, 1,
                   limits.maxSamplesPerPixel);
  if (settings.tileSize < limits.minTileSize || settings.tileSize > limits.maxTileSize)
    return outside("render.tile_size", settings.tileSize, limits.minTileSize, limits.maxTileSize);
  if (frameEnd < frameStart)
    return LimitViolation{fieldPrefix + "timeline.frame_end",
                          fmt::format("{} is before frame_start {}", frameEnd, frameStart)};
  const int64_t frames = frameEnd - frameStart + 1;
  if (frames > limits.maxFrames)
    return LimitViolation{fieldPrefix + "timeline.frame_end",
                          fmt::format("{} frames, the limit is {}", frames, limits.maxFrames)};
  const uint64_t tiles = static_cast<uint64_t>(frames) *
                         tilesAcross(camera.width(), settings.tileSize) *
                         tilesAcross(camera.height(), settings.tileSize);
  if (tiles > limits.maxTilesPerJob)
    return LimitViolation{fieldPrefix + "render.tile_size",
                          fmt::format("the render would have {} tiles, the limit is {}", tiles,
                                      limits.maxTilesPerJob)};
  return std::nullopt;
}

}  // namespace tessera
