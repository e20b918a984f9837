#pragma once
// The local farm: an in-process master on 127.0.0.1 (ephemeral port) and N worker threads that
// talk to it over real gRPC, so the path a user tries first is the path a cluster uses.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "node/worker/tile_backend.h"
#include "tessera/v1/farm.pb.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct LocalFarmOptions {
  std::filesystem::path scenePath;  // scene file; its directory is the asset root
  std::optional<v1::Scene> scene;   // the scene already loaded (with overrides); else loaded
  std::string output;               // EXR path or pattern ("shot.####.exr"); '#' in the name only
  std::optional<int> frameStart;    // inclusive range; unset: the scene's timeline
  std::optional<int> frameEnd;
  // Render threads in all, shared out among the workers by shareThreads (thread_share.h):
  // 0 is one per core, or one per worker when more workers are asked for.
  int threads = 0;
  // 0: one worker with every thread, so the frame is prepared (BVH, textures, radiosity) once.
  // More workers than an explicit `threads` is refused (std::invalid_argument).
  int workers = 0;
  bool writePreview = true;                      // PNG beside each frame
  bool quiet = false;                            // no progress lines
  std::shared_ptr<TileBackend> backend;          // null: the renderer library (tests plug a double)
  std::optional<v1::AdaptiveSampling> adaptive;  // farm-level adaptive sampling
};

struct LocalFarmReport {
  uint64_t tilesRendered = 0;  // renders by the workers (retries included)
  std::string error;           // why the job failed, when it did
};

// Runs the job to the end; returns 0 when every frame is in place, 1 otherwise (the reason is
// logged and, with `report`, returned). Throws SceneError / InvalidJob for a bad scene or flags.
int runLocalFarm(const LocalFarmOptions& options, LocalFarmReport* report = nullptr);

}  // namespace tessera::node
