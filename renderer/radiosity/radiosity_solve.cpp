#include "renderer/radiosity/radiosity_solve.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <string>

#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/gauss_seidel_solver.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/point_light_irradiance.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/solution_key.h"

namespace tessera::radiosity {

RadiositySolution solveRadiosity(const std::vector<RadiositySurface>& surfaces,
                                 const RadiositySettings& settings,
                                 const SnapshotObserver& snapshots) {
  return solveRadiosity(surfaces, {}, settings, snapshots);
}

RadiositySolution solveRadiosity(const std::vector<RadiositySurface>& surfaces,
                                 const std::vector<RadiosityPointLight>& pointLights,
                                 const RadiositySettings& settings,
                                 const SnapshotObserver& snapshots) {
  const auto start = std::chrono::steady_clock::now();
  validate(settings);
  for (size_t k = 0; k < pointLights.size(); ++k) {
    const RadiosityPointLight& l = pointLights[k];
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(l.position[c]) || !std::isfinite(l.intensity[c]) || l.intensity[c] < 0.0f)
        throw RadiosityError("radiosity point light " + std::to_string(k) +
                             ": position and intensity must be finite, intensity >= 0");
  }
  const uint64_t key = solutionKey(surfaces, settings, pointLights);
  const PatchMesh mesh =
      buildPatchMesh(surfaces, settings.patchSize, settings.maxPatches, settings.shooterGroup);
  if (mesh.degenerateTriangles > 0)
    spdlog::warn("radiosity: {} degenerate triangles have no patches", mesh.degenerateTriangles);
  const PatchScene scene(mesh);
  const auto calculator = makeFormFactorCalculator(scene, settings);
  const FormFactorRows rows(*calculator, mesh.shooters.size(), mesh.patches.size(),
                            settings.rowCacheBytes);
  SolveReport report;
  report.method = settings.method;
  RadiosityState initial = RadiosityState::initial(mesh, pointLightIrradiance(scene, pointLights));
  RadiosityState state;
  if (settings.solver == RadiositySolver::kGaussSeidel) {
    state = solveGaussSeidel(mesh, rows, settings, initial, report);
  } else {
    int64_t nextSnapshot = snapshots.every;
    RoundObserver observer;
    if (snapshots.every > 0 && snapshots.onSnapshot) {
      observer = [&](const RadiosityState& current, int64_t shots) {
        if (shots < nextSnapshot) return;
        nextSnapshot = shots + snapshots.every;
        SolveReport partial = report;
        partial.shots = shots;
        partial.message = "snapshot after " + std::to_string(shots) + " shots";
        snapshots.onSnapshot(makeSolution(mesh, current, partial, key));
      };
    }
    state = solveProgressive(mesh, rows, settings, std::move(initial), report, observer);
  }
  report.raysTraced = scene.raysTraced();
  spdlog::info("radiosity: {} ({} patches, {} form factors, {} rays, {:.3f} s)", report.message,
               mesh.patches.size(), toString(settings.method), report.raysTraced,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return makeSolution(mesh, state, report, key);
}

std::shared_ptr<const RadiositySolution> solveRadiosityCached(
    const std::vector<RadiositySurface>& surfaces, const RadiositySettings& settings,
    SolutionCache& cache, const std::vector<RadiosityPointLight>& pointLights) {
  validate(settings);
  return cache.findOrSolve(solutionKey(surfaces, settings, pointLights),
                           [&] { return solveRadiosity(surfaces, pointLights, settings); });
}

}  // namespace tessera::radiosity
