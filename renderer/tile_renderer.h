#pragma once
// The renderer's entry point for a farm worker or a local render: prepare a scene once for a
// frame, then render any rectangle of it. Pure function of (scene, frame, rect): the pixels do
// not depend on tile size, thread count or order.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "renderer/util/image_buffer.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

// A half-open pixel rectangle [x0, x1) x [y0, y1), y down from the top row.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// Counters a render reports (for logs, benchmarks and the farm's task results).
struct RenderStats {
  std::atomic<uint64_t> cameraRays{0};
  std::atomic<uint64_t> shadowRays{0};
  std::atomic<uint64_t> bounceRays{0};
  std::atomic<uint64_t> samples{0};
  std::atomic<uint64_t> nonFiniteSamples{0};  // counted, reported and dropped
};

class PreparedFrame;  // scene geometry, lights, camera for one frame (Embree scene inside)

// Loads nothing from disk: `scene` is already parsed; asset paths resolve against `assetRoot`.
// Throws tessera::SceneError with a field path on invalid input.
std::shared_ptr<const PreparedFrame> prepareFrame(const v1::Scene& scene,
                                                  const std::filesystem::path& assetRoot,
                                                  int frame);
// The same frame for `tessera plan`: every decision made and noted, but the radiosity solve only
// estimated (its cost noted), so the frame cannot render the radiosity or hybrid integrators.
std::shared_ptr<const PreparedFrame> planFrame(const v1::Scene& scene,
                                               const std::filesystem::path& assetRoot, int frame);

// Channels a tile carries: "R","G","B","A" then the layers asked for in render.output.channels.
std::vector<std::string> outputChannels(const v1::Scene& scene);

// Renders `rect` of the frame with oneTBB (threads from the caller's task arena).
// `cancel`, when non-null and set, stops the render early (the result is then incomplete).
ImageBuffer renderRect(const PreparedFrame& frame, PixelRect rect, RenderStats* stats = nullptr,
                       const std::atomic<bool>* cancel = nullptr);

}  // namespace tessera
