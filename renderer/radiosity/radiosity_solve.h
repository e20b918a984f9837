#pragma once
// The whole solve in one call, for the renderer: validate, mesh into patches, build the Embree
// patch scene, compute form factors with the chosen method and run the chosen solver.
#include <functional>
#include <memory>
#include <vector>

#include "renderer/radiosity/radiosity_point_light.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_solution.h"
#include "renderer/radiosity/radiosity_surface.h"
#include "renderer/radiosity/solution_cache.h"

namespace tessera::radiosity {

// Called with the current (partial) solution after every `every` shots of a progressive solve,
// as the seed shows the scene after each step; its report says how many shots were taken.
struct SnapshotObserver {
  int64_t every = 0;  // 0: never
  std::function<void(const RadiositySolution&)> onSnapshot;
};

// Throws RadiosityError for invalid settings or surfaces. An unconverged solve is not an error:
// the report says so (report.converged, report.message) and every value is finite.
RadiositySolution solveRadiosity(const std::vector<RadiositySurface>& surfaces,
                                 const RadiositySettings& settings,
                                 const SnapshotObserver& snapshots = {});

// With point (and spot) lights, whose first bounce is direct light like that of emitting patches.
RadiositySolution solveRadiosity(const std::vector<RadiositySurface>& surfaces,
                                 const std::vector<RadiosityPointLight>& pointLights,
                                 const RadiositySettings& settings,
                                 const SnapshotObserver& snapshots = {});

// The same through `cache`, keyed by solutionKey(surfaces, settings, pointLights).
std::shared_ptr<const RadiositySolution> solveRadiosityCached(
    const std::vector<RadiositySurface>& surfaces, const RadiositySettings& settings,
    SolutionCache& cache, const std::vector<RadiosityPointLight>& pointLights = {});

}  // namespace tessera::radiosity
