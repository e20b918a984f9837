#pragma once
// The renderer's entry point for a farm worker or a local render: prepare a scene once for a
// frame, then render any rectangle of it. Pure function of (scene, frame, rect): the pixels do
// not depend on tile size, thread count or order.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "renderer/render_plan.h"
#include "renderer/render_stats.h"
#include "renderer/util/image_buffer.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

// A half-open pixel rectangle [x0, x1) x [y0, y1), y down from the top row.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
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
ImageBuffer renderRect(const PreparedFrame& frame, PixelRect rect, RenderStats* stats = nullptr,
                       const std::atomic<bool>* cancel = nullptr);

}  // namespace tessera
