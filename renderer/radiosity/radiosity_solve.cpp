#include "renderer/radiosity/radiosity_solve.h"

#include <spdlog/spdlog.h>

#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/gauss_seidel_solver.h"
#include "renderer/radiosity/patch_mesh.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/solution_key.h"

namespace tessera::radiosity {

RadiositySolution solveRadiosity(const std::vector<RadiositySurface>& surfaces,
                                 const RadiositySettings& settings,
                                 const SnapshotObserver& snapshots) {
  validate(settings);
  const uint64_t key = solutionKey(surfaces, settings);
  const PatchMesh mesh = buildPatchMesh(surfaces, settings.patchSize, settings.maxPatches);
  if (mesh.degenerateTriangles > 0)
    spdlog::warn("radiosity: {} degenerate triangles have no patches", mesh.degenerateTriangles);
  const PatchScene scene(mesh);
  const auto calculator = makeFormFactorCalculator(scene, settings);
  const FormFactorRows rows(*calculator, mesh.patches.size(), settings.rowCacheBytes);
  SolveReport report;
  report.method = settings.method;
  RadiosityState state;
  if (settings.solver == RadiositySolver::kGaussSeidel) {
    state = solveGaussSeidel(mesh, rows, settings, report);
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
    state = solveProgressive(mesh, rows, settings, report, observer);
  }
  report.raysTraced = scene.raysTraced();
  spdlog::info("radiosity: {} ({} patches, {} form factors, {} rays)", report.message,
               mesh.patches.size(), toString(settings.method), report.raysTraced);
  return makeSolution(mesh, state, report, key);
}

std::shared_ptr<const RadiositySolution> solveRadiosityCached(
    const std::vector<RadiositySurface>& surfaces, const RadiositySettings& settings,
    SolutionCache& cache) {
  validate(settings);
  return cache.findOrSolve(solutionKey(surfaces, settings),
                           [&] { return solveRadiosity(surfaces, settings); });
}

}  // namespace tessera::radiosity
