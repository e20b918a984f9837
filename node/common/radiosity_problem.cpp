#include "node/common/radiosity_problem.h"

#include <fmt/format.h>

#include <map>

#include "renderer/prepared_frame.h"
#include "renderer/radiosity/radiosity_settings_proto.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/render_plan.h"

namespace tessera::node {

std::optional<RadiosityProblem> farmRadiosityProblem(const v1::Scene& scene,
                                                     const std::filesystem::path& assetRoot,
                                                     int frame, bool withMesh) {
  if (radiosity::fromProto(scene.render().radiosity()).solver !=
      radiosity::RadiositySolver::kProgressive)
    return std::nullopt;
  // Integrators that take no solution: known from the scene alone, without building the frame.
  const auto integrator = scene.render().integrator();
  if (integrator == v1::INTEGRATOR_DISTRIBUTED || integrator == v1::INTEGRATOR_PATH)
    return std::nullopt;
  if (integrator == v1::INTEGRATOR_AUTO &&
      effectiveSettings(scene).samplesPerPixel > kAutoHybridMaxSamples)
    return std::nullopt;
  // The renderer's own decisions: the plan says whether the frame takes a solution and with
  // which settings (the cheap hybrid's for auto at few samples).
  const auto build = buildFrame(scene, assetRoot, frame);
  const RenderPlan plan = planFrame(scene, frame, summarizeGeometry(scene, build->geometry));
  if (!plan.radiosity) return std::nullopt;
  RadiosityProblem problem;
  problem.input = radiosityInput(*build);
  // Nothing to mesh or nothing to shoot from: the (zero) solution is not worth a round trip.
  if (problem.input.surfaces.empty() || !problem.input.hasEmitters) return std::nullopt;
  problem.settings =
      radiositySettingsFor(scene.render().radiosity(), plan.cheapRadiosity, problem.input);
  problem.movingObjects = plan.movingObjects;
  problem.key =
      radiosity::solutionKey(problem.input.surfaces, problem.settings, problem.input.pointLights);
  if (withMesh)
    problem.mesh = std::make_shared<radiosity::PatchMesh>(radiosity::buildPatchMesh(
        problem.input.surfaces, problem.settings.patchSize, problem.settings.maxPatches));
  return problem;
}

RadiosityFrameGroups groupRadiosityFrames(const v1::Scene& scene,
                                          const std::filesystem::path& assetRoot,
                                          const std::vector<int>& frames) {
  RadiosityFrameGroups groups;
  std::map<uint64_t, size_t> solveOfKey;
  int moving = 0;
  for (int frame : frames) {
    const auto problem = farmRadiosityProblem(scene, assetRoot, frame, false);
    if (!problem) continue;
    if (frame == frames.front()) moving = problem->movingObjects;
    auto [it, added] = solveOfKey.emplace(problem->key, groups.solves.size());
    if (added) {
      groups.solves.emplace_back();
      groups.keys.push_back(problem->key);
    }
    groups.solves[it->second].push_back(frame);
  }
  if (groups.solves.empty()) return groups;
  const size_t count = frames.size();
  if (groups.solves.size() == 1)
    groups.note = fmt::format(
        "radiosity: one solve on the farm for {} frame{} (the static geometry is the same in "
        "every frame){}",
        count, count == 1 ? "" : "s",
        moving ? fmt::format("; {} object(s) moving within the shutter are left out of the solve "
                             "and traced only",
                             moving)
               : "");
  else
    groups.note = fmt::format(
        "radiosity: {} solves on the farm for {} frames (the geometry, lights or materials "
        "that radiosity sees change between frames, so frames that differ are solved "
        "separately; frames that match share a solve){}",
        groups.solves.size(), count,
        moving ? fmt::format("; {} object(s) moving within the shutter are left out and traced "
                             "only",
                             moving)
               : "");
  return groups;
}

}  // namespace tessera::node
