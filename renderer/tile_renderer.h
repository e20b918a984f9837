#pragma once
// The renderer's entry point for a farm worker or a local render: prepare a scene once for a
// frame, then render any rectangle of it. Pure function of (scene, frame, rect): the pixels do
// not depend on tile size, thread count or order.
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "renderer/render_plan.h"
#include "renderer/render_stats.h"
#include "renderer/tile_statistics.h"
#include "renderer/util/image_buffer.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

// A half-open pixel rectangle [x0, x1) x [y0, y1), y down from the top row.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// A half-open range [begin, end) of sample indices: a sample pass. Sample j of a pixel is the
// same whatever pass renders it, so passes [0, n) and [n, 2n) together are the samples of [0, 2n).
struct SampleRange {
  uint32_t begin = 0, end = 0;
  uint32_t count() const { return end - begin; }
};

class PreparedFrame;  // scene geometry, lights, camera for one frame (Embree scene inside)
struct RadiositySnapshots;

// Build, plan, then (when the plan uses it) solve radiosity. `scene` is already parsed; asset
// paths resolve against `assetRoot`. Throws tessera::SceneError with a field path on invalid
// input. `snapshots`: views of a progressive radiosity solve (radiosity_bridge.h).
std::shared_ptr<const PreparedFrame> prepareFrame(const v1::Scene& scene,
                                                  const std::filesystem::path& assetRoot, int frame,
                                                  const RadiositySnapshots* snapshots = nullptr);

// Renders `rect` of the frame with oneTBB (threads from the caller's task arena).
// `cancel`, when non-null and set, stops the render early (the result is then incomplete).
// `samples`: render exactly these sample indices of every pixel (a farm sample pass; the scene's
// per-pixel adaptive subdivision is off), instead of the scene's samples_per_pixel.
// `statistics`, when non-null, receives the tile's noise estimate (tile_statistics.h).
ImageBuffer renderRect(const PreparedFrame& frame, PixelRect rect, RenderStats* stats = nullptr,
                       const std::atomic<bool>* cancel = nullptr,
                       std::optional<SampleRange> samples = std::nullopt,
                       TileStatistics* statistics = nullptr);

}  // namespace tessera
