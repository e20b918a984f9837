#include "node/worker/radiosity_shooter.h"

#include <fmt/format.h>

#include "node/common/radiosity_problem.h"
#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/progress_serialization.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/round_partial.h"
#include "renderer/radiosity/solution_key.h"

namespace tessera::node {

struct RadiosityShooter::Context {
  std::string sceneHash;
  int frame = 0;
  RadiosityProblem problem;
  std::unique_ptr<radiosity::PatchScene> scene;
  std::unique_ptr<radiosity::FormFactorCalculator> calculator;
  std::unique_ptr<radiosity::FormFactorRows> rows;
};

RadiosityShooter::RadiosityShooter(int threads)
    : arena_(threads > 0 ? threads : tbb::task_arena::automatic) {}

RadiosityShooter::~RadiosityShooter() = default;

std::shared_ptr<RadiosityShooter::Context> RadiosityShooter::context(
    const std::string& sceneHash, const v1::Scene& scene, const std::filesystem::path& assetRoot,
    int frame) {
  std::lock_guard lock(mutex_);
  if (last_ && last_->sceneHash == sceneHash && last_->frame == frame) return last_;
  auto context = std::make_shared<Context>();
  context->sceneHash = sceneHash;
  context->frame = frame;
  arena_.execute([&] {
    auto problem = farmRadiosityProblem(scene, assetRoot, frame, true);
    if (!problem)
      throw std::runtime_error(
          fmt::format("radiosity shooter: frame {} of this scene has no progressive radiosity "
                      "solve",
                      frame));
    context->problem = std::move(*problem);
    context->scene = std::make_unique<radiosity::PatchScene>(*context->problem.mesh);
    context->calculator =
        radiosity::makeFormFactorCalculator(*context->scene, context->problem.settings);
    context->rows = std::make_unique<radiosity::FormFactorRows>(
        *context->calculator, context->problem.mesh->shooters.size(),
        context->problem.mesh->patches.size(), context->problem.settings.rowCacheBytes);
  });
  last_ = context;
  return context;
}

std::string RadiosityShooter::shoot(const std::string& sceneHash, const v1::Scene& scene,
                                    const std::filesystem::path& assetRoot, int frame,
                                    const v1::RadiosityShooterTask& task,
                                    const std::string& inputBytes) {
  const auto c = context(sceneHash, scene, assetRoot, frame);
  const std::string key = radiosity::keyToHex(c->problem.key);
  if (key != task.solution_key())
    throw std::runtime_error(fmt::format(
        "radiosity shooter: this worker's patch mesh has solution key {}, the master's is {} "
        "(a different build or scene assets)",
        key, task.solution_key()));
  const radiosity::RoundInput input = radiosity::deserializeRoundInput(
      std::vector<uint8_t>(inputBytes.begin(), inputBytes.end()), c->problem.mesh->shooters.size());
  if (input.key != c->problem.key || input.round != task.round())
    throw std::runtime_error(fmt::format(
        "radiosity shooter: the round input is round {} of key {}, the task round {} of key {}",
        input.round, radiosity::keyToHex(input.key), task.round(), task.solution_key()));
  std::vector<uint8_t> bytes;
  arena_.execute([&] {
    bytes = radiosity::serializeRoundPartial(
        radiosity::shootPartial(*c->problem.mesh, *c->rows, input, task.part(), task.parts()));
  });
  return std::string(bytes.begin(), bytes.end());
}

std::string RadiosityShooter::headStart(const std::string& sceneHash, const v1::Scene& scene,
                                        const std::filesystem::path& assetRoot, int frame,
                                        const radiosity::PreparedSolve& prepared,
                                        const std::function<bool()>& keepGoing) {
  const auto c = context(sceneHash, scene, assetRoot, frame);
  if (c->problem.key != prepared.key)
    throw std::runtime_error(fmt::format(
        "radiosity head start: this worker's patch mesh has solution key {}, its preparation {}",
        radiosity::keyToHex(c->problem.key), radiosity::keyToHex(prepared.key)));
  const radiosity::PatchMesh& mesh = *c->problem.mesh;
  std::vector<uint8_t> bytes;
  arena_.execute([&] {
    radiosity::ProgressiveRounds solve(
        mesh, c->problem.settings,
        radiosity::RadiosityState::initial(mesh, prepared.pointIrradiance));
    radiosity::shootRounds(solve, mesh, *c->rows, keepGoing);
    bytes = radiosity::serializeProgress(c->problem.key, solve.progress());
  });
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace tessera::node
