// The production TileBackend: prepares each (scene, frame) once and renders rects with oneTBB.
#include <tbb/task_arena.h>

#include <list>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "node/common/radiosity_problem.h"
#include "node/worker/tile_backend.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/render_plan.h"

namespace tessera::node {

std::string TileBackend::prepareRadiosity(const std::string&, const v1::Scene&,
                                          const std::filesystem::path&, int) {
  const std::vector<uint8_t> bytes = radiosity::serializePreparedSolve({});
  return std::string(bytes.begin(), bytes.end());
}

namespace {

class RendererBackend final : public TileBackend {
 public:
  explicit RendererBackend(int threads)
      : arena_(threads > 0 ? threads : tbb::task_arena::automatic) {}

  ImageBuffer render(const std::string& sceneHash, const v1::Scene& scene,
                     const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    const auto prepared = preparedFrame(sceneHash, scene, assetRoot, frame);
    ImageBuffer tile;
    arena_.execute([&] { tile = renderRect(*prepared, rect, &stats, &cancel); });
    return tile;
  }

  std::string prepareRadiosity(const std::string&, const v1::Scene& scene,
                               const std::filesystem::path& assetRoot, int frame) override {
    std::string bytes;
    arena_.execute([&] { bytes = prepareFarmSolve(scene, assetRoot, frame); });
    return bytes;
  }

  void useRadiositySolution(const std::string& sceneHash, int frame,
                            std::shared_ptr<const radiosity::RadiositySolution> solution) override {
    std::lock_guard lock(mutex_);
    solutions_[{sceneHash, frame}] = std::move(solution);
  }

  ImageBuffer renderPass(const std::string& sceneHash, const v1::Scene& scene,
                         const std::filesystem::path& assetRoot, int frame, PixelRect rect,
                         SampleRange samples, const std::atomic<bool>& cancel, RenderStats& stats,
                         TileStatistics& statistics) override {
    const auto prepared = preparedFrame(sceneHash, scene, assetRoot, frame);
    ImageBuffer tile;
    arena_.execute(
        [&] { tile = renderRect(*prepared, rect, &stats, &cancel, samples, &statistics); });
    return tile;
  }

 private:
  // Consecutive tiles mostly share a frame; a few prepared frames cover prefetching and
  // interleaved jobs without holding every frame's geometry.
  static constexpr size_t kPreparedFramesKept = 3;

  std::shared_ptr<const PreparedFrame> preparedFrame(const std::string& sceneHash,
                                                     const v1::Scene& scene,
                                                     const std::filesystem::path& assetRoot,
                                                     int frame) {
    const auto key = std::make_pair(sceneHash, frame);
    {
      std::lock_guard lock(mutex_);
      for (auto it = prepared_.begin(); it != prepared_.end(); ++it)
        if (it->first == key) {
          prepared_.splice(prepared_.begin(), prepared_, it);
          return it->second;
        }
    }
    std::shared_ptr<const radiosity::RadiositySolution> solution;
    {
      std::lock_guard lock(mutex_);
      auto it = solutions_.find(key);
      if (it != solutions_.end()) solution = it->second;
    }
    std::shared_ptr<const PreparedFrame> prepared;
    arena_.execute([&] {
      if (!solution) {
        prepared = prepareFrame(scene, assetRoot, frame);
        return;
      }
      auto build = buildFrame(scene, assetRoot, frame);
      RenderPlan plan = planFrame(scene, frame, summarizeGeometry(scene, build->geometry));
      std::shared_ptr<const RadiositySolutionView> view;
      if (plan.radiosity) view = radiosityViewOf(*build, plan, solution);
      prepared =
          std::make_shared<const PreparedFrame>(std::move(build), std::move(plan), std::move(view));
    });
    std::lock_guard lock(mutex_);
    prepared_.emplace_front(key, prepared);
    if (prepared_.size() > kPreparedFramesKept) prepared_.pop_back();
    return prepared;
  }

  tbb::task_arena arena_;
  std::mutex mutex_;
  std::list<std::pair<std::pair<std::string, int>, std::shared_ptr<const PreparedFrame>>> prepared_;
  std::map<std::pair<std::string, int>, std::shared_ptr<const radiosity::RadiositySolution>>
      solutions_;
};

}  // namespace

ImageBuffer TileBackend::renderPass(const std::string&, const v1::Scene&,
                                    const std::filesystem::path&, int, PixelRect, SampleRange,
                                    const std::atomic<bool>&, RenderStats&, TileStatistics&) {
  throw std::runtime_error("this worker's renderer cannot render sample passes");
}

std::shared_ptr<TileBackend> makeRendererBackend(int threads) {
  return std::make_shared<RendererBackend>(threads);
}

}  // namespace tessera::node
