#pragma once
// What a worker renders tiles with. Production uses the renderer library; tests of the farm's
// plumbing may plug in a double, so a network test does not depend on ray tracing.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "renderer/tile_renderer.h"
#include "renderer/util/image_buffer.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::radiosity {
struct RadiositySolution;
}

namespace tessera::node {

class TileBackend {
 public:
  virtual ~TileBackend() = default;
  // Renders `rect` of `frame`. `sceneHash` identifies `scene` (for caches); asset paths resolve
  // against `assetRoot`. Returns early (incomplete) when `cancel` becomes true.
  virtual ImageBuffer render(const std::string& sceneHash, const v1::Scene& scene,
                             const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                             const std::atomic<bool>& cancel, RenderStats& stats) = 0;
  // The farm's radiosity solution for (sceneHash, frame), given before that frame's tiles:
  // frames prepared from then on shade with it instead of solving. Doubles may ignore it.
  virtual void useRadiositySolution(const std::string& sceneHash, int frame,
                                    std::shared_ptr<const radiosity::RadiositySolution> solution) {
    (void)sceneHash, (void)frame, (void)solution;
  }
  // A radiosity setup task: the PreparedSolve bytes of the solve of `frame`
  // (prepareFarmSolve). Doubles that render no radiosity answer that the frame needs no farm
  // solve.
  virtual std::string prepareRadiosity(const std::string& sceneHash, const v1::Scene& scene,
                                       const std::filesystem::path& assetRoot, int frame);
  // A sample pass of adaptive sampling: exactly the sample indices `samples` of every pixel,
  // with the tile's noise statistics. Backends that cannot say how noisy their tile is refuse.
  virtual ImageBuffer renderPass(const std::string& sceneHash, const v1::Scene& scene,
                                 const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                                 SampleRange samples, const std::atomic<bool>& cancel,
                                 RenderStats& stats, TileStatistics& statistics);
};

// The renderer library on a oneTBB arena of `threads` threads (0: every core).
std::shared_ptr<TileBackend> makeRendererBackend(int threads);

}  // namespace tessera::node
