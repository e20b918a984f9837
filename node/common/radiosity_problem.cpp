#include "node/common/radiosity_problem.h"

#include <fmt/format.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <map>

#include "node/common/content_hash.h"
#include "renderer/prepared_frame.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/point_light_irradiance.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity/radiosity_settings_proto.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/render_plan.h"
#include "renderer/scene_loader.h"
#include "renderer/transforms.h"

namespace tessera::node {

namespace {

// Bumped when meshing or the prepared bytes change, so a stored preparation of an older build
// is not reused.
constexpr std::string_view kFarmSolveKeyVersion =
    "tessera farm radiosity solve 3";  // 3: exposed patch areas

// Integrators that take no solution: known from the scene alone.
bool integratorTakesSolution(const v1::Scene& scene) {
  if (radiosity::fromProto(scene.render().radiosity()).solver !=
      radiosity::RadiositySolver::kProgressive)
    return false;
  const auto integrator = scene.render().integrator();
  if (integrator == v1::INTEGRATOR_DISTRIBUTED || integrator == v1::INTEGRATOR_PATH) return false;
  if (integrator == v1::INTEGRATOR_AUTO &&
      effectiveSettings(scene).samplesPerPixel > kAutoHybridMaxSamples)
    return false;
  return true;
}

int movingWithinShutter(const v1::Scene& scene, int frame) {
  const ShutterInterval shutter = frameShutter(scene, frame);
  int moving = 0;
  for (const auto& object : scene.objects())
    moving += movesDuring(object, shutter.open, shutter.close);
  return moving;
}

}  // namespace

std::optional<RadiosityProblem> farmRadiosityProblem(const v1::Scene& scene,
                                                     const std::filesystem::path& assetRoot,
                                                     int frame, bool withMesh) {
  if (!integratorTakesSolution(scene)) return std::nullopt;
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
    problem.mesh = std::make_shared<radiosity::PatchMesh>(
        radiosity::buildPatchMesh(problem.input.surfaces, problem.settings.patchSize,
                                  problem.settings.maxPatches, problem.settings.shooterGroup));
  return problem;
}

std::string prepareFarmSolve(const v1::Scene& scene, const std::filesystem::path& assetRoot,
                             int frame) {
  radiosity::PreparedSolve prepared;
  if (auto problem = farmRadiosityProblem(scene, assetRoot, frame, true)) {
    prepared.needed = true;
    prepared.key = problem->key;
    prepared.settings = problem->settings;
    prepared.mesh = *problem->mesh;
    const radiosity::PatchScene patchScene(prepared.mesh);
    prepared.pointIrradiance =
        radiosity::pointLightIrradiance(patchScene, problem->input.pointLights);
  }
  const std::vector<uint8_t> bytes = radiosity::serializePreparedSolve(prepared);
  return std::string(bytes.begin(), bytes.end());
}

bool mayTakeFarmSolve(const v1::Scene& scene) {
  if (!integratorTakesSolution(scene)) return false;
  for (const auto& object : scene.objects())
    if (object.has_mesh() || object.has_quad() || object.has_polygon()) return true;
  // Spheres alone do not ask for a farm solve (its setup task would cost every sphere scene a
  // round trip): they join the solve of the flat surfaces they sit among, and a scene of
  // spheres only is solved by the worker that renders it.
  for (const auto& light : scene.lights())
    if (light.has_rect()) return true;  // meshed as a static emissive quad
  return false;
}

std::string farmSolveKey(const v1::Scene& scene, const std::vector<AssetHash>& assets, int frame) {
  ContentHasher hasher;
  hasher.update(kFarmSolveKeyVersion);
  // Placement is hashed per object below as the frame sees it; camera and timeline do not reach
  // the radiosity input otherwise.
  v1::Scene description = scene;
  description.clear_camera();
  description.clear_timeline();
  for (auto& object : *description.mutable_objects()) {
    object.clear_transform();
    object.clear_animation();
  }
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    description.SerializeToCodedStream(&coded);
  }
  const auto length = static_cast<uint64_t>(bytes.size());
  hasher.update(std::string_view(reinterpret_cast<const char*>(&length), sizeof length));
  hasher.update(bytes);
  for (const auto& asset : assets) {
    hasher.update(asset.path);
    hasher.update(std::string_view("\0", 1));
    hasher.update(asset.contentHash);
    hasher.update(std::string_view("\0", 1));
  }
  // The build places a static object with its transform at shutter open (scene_geometry.cpp)
  // and leaves a moving one out of the radiosity input.
  const ShutterInterval shutter = frameShutter(scene, frame);
  for (const auto& object : scene.objects()) {
    const bool moving = movesDuring(object, shutter.open, shutter.close);
    hasher.update(moving ? "m" : "s");
    if (moving) continue;
    const Imath::M44d m = transformAt(object, shutter.open);
    hasher.update(std::string_view(reinterpret_cast<const char*>(&m[0][0]), sizeof(double) * 16));
  }
  return hasher.finish();
}

RadiosityFrameGroups groupRadiosityFrames(const v1::Scene& scene,
                                          const std::vector<AssetHash>& assets,
                                          const std::vector<int>& frames) {
  RadiosityFrameGroups groups;
  if (frames.empty() || !mayTakeFarmSolve(scene)) return groups;
  std::map<std::string, size_t> solveOfKey;
  for (int frame : frames) {
    auto [it, added] = solveOfKey.emplace(farmSolveKey(scene, assets, frame), groups.solves.size());
    if (added) {
      groups.solves.emplace_back();
      groups.keys.push_back(it->first);
    }
    groups.solves[it->second].push_back(frame);
  }
  const int moving = movingWithinShutter(scene, frames.front());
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
        "radiosity: {} solves on the farm for {} frames (objects that radiosity sees are placed "
        "differently between frames, so frames that differ are solved separately; frames that "
        "match share a solve){}",
        groups.solves.size(), count,
        moving ? fmt::format("; {} object(s) moving within the shutter are left out and traced "
                             "only",
                             moving)
               : "");
  return groups;
}

}  // namespace tessera::node
