#pragma once
// A worker's side of farm radiosity: rebuilds the solve's patch mesh and patch scene from the
// job's scene (once per scene and frame, with its form-factor row cache, so later rounds reuse
// the rows it computed), checks the solution key against the master's, and shoots a slice of a
// round's shooters into fixed-point partial sums. The worker that prepares a solve may first
// shoot its opening rounds alone (a head start), as a local solve would.
#include <tbb/task_arena.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "renderer/radiosity/prepared_solve.h"
#include "tessera/v1/farm.pb.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

class RadiosityShooter {
 public:
  explicit RadiosityShooter(int threads);
  ~RadiosityShooter();

  // The partial's bytes. Throws std::runtime_error (a key that differs from the master's, bad
  // input bytes, a scene without the solve).
  std::string shoot(const std::string& sceneHash, const v1::Scene& scene,
                    const std::filesystem::path& assetRoot, int frame,
                    const v1::RadiosityShooterTask& task, const std::string& inputBytes);

  // Shoots the solve of `frame` from the initial state of `prepared` (its setup task's result,
  // whose point-light irradiance the master starts from too), round after round as a local
  // solve does (the same bits), until it is done or `keepGoing()` (asked after each round) says
  // stop, and returns the progress's bytes (radiosity/progress_serialization.h). Throws like
  // shoot() for a frame without a progressive solve or a key that differs from `prepared`'s.
  std::string headStart(const std::string& sceneHash, const v1::Scene& scene,
                        const std::filesystem::path& assetRoot, int frame,
                        const radiosity::PreparedSolve& prepared,
                        const std::function<bool()>& keepGoing);

 private:
  struct Context;
  std::shared_ptr<Context> context(const std::string& sceneHash, const v1::Scene& scene,
                                   const std::filesystem::path& assetRoot, int frame);

  tbb::task_arena arena_;
  std::mutex mutex_;
  std::shared_ptr<Context> last_;
};

}  // namespace tessera::node
