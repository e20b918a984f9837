#pragma once
// Connects a built frame to the radiosity solver: the frame's static triangles become radiosity
// surfaces (one per object and material), and each static sphere of the scene one surface of its
// mesh (radiosity/quadric_mesh.h), and the solution is computed once per distinct scene
// (a process-wide cache keyed by the solution hash). The prepared frame takes the solution as
// an input, for the `radiosity` and `hybrid` integrators.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "renderer/prepared_frame.h"
#include "renderer/radiosity/radiosity_point_light.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_surface.h"

namespace tessera {

namespace radiosity {
struct RadiositySolution;
}

// Where each (object, primitive) of the frame went in the radiosity input.
struct RadiosityTriangleRef {
  int surface = -1;      // -1: not in the solution (moving, or a light's geometry)
  int triangle = -1;     // a sphere's: its mesh's triangle under the hit (locateOnQuadric)
  bool swapped = false;  // vertices 1 and 2 exchanged so the front side is the renderer's
};

struct RadiosityInput {
  std::vector<radiosity::RadiositySurface> surfaces;
  std::vector<radiosity::RadiosityPointLight> pointLights;  // point and spot lights
  std::vector<std::vector<RadiosityTriangleRef>> refs;      // [object][primitive]
  bool hasEmitters = false;  // emissive surfaces or point lights to shoot from
};

RadiosityInput radiosityInput(const FrameBuild& build);

// Radiosity settings: the scene's, and with `cheap` (the hybrid that `auto` picks for few samples
// per pixel, RenderPlan::cheapRadiosity) coarser defaults for the fields it leaves unset:
// patches of 1/kHybridPatchDivisor of the surfaces' diagonal and a coarse hemicube
// (render_plan.h). An explicit hybrid keeps the accurate defaults.
radiosity::RadiositySettings radiositySettingsFor(const v1::RadiositySettings& proto, bool cheap,
                                                  const RadiosityInput& input);

// Optional views of the progressive solve after every `every` shots, as the seed shows the
// scene after each step: `show` is called with a frame that displays the partial solution
// through the camera (the `radiosity` integrator), and the shot count.
struct RadiositySnapshots {
  int64_t every = 0;
  std::function<void(const PreparedFrame& frame, int64_t shots)> show;
};

// The radiosity solution of a frame whose plan uses one (plan.radiosity). With snapshots the
// solve is run afresh so that every step can be shown; otherwise it comes from the cache.
std::shared_ptr<const RadiositySolutionView> solveFrameRadiosity(
    const std::shared_ptr<const FrameBuild>& build, const RenderPlan& plan,
    const RadiositySnapshots* snapshots = nullptr);

// A view of a solution computed elsewhere (a farm's, fetched by hash) for a frame whose plan
// uses radiosity: its key must be the key of the frame's radiosity input and settings, else
// std::runtime_error names both.
std::shared_ptr<const RadiositySolutionView> radiosityViewOf(
    const FrameBuild& build, const RenderPlan& plan,
    std::shared_ptr<const radiosity::RadiositySolution> solution);

}  // namespace tessera
