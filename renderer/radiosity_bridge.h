#pragma once
// Connects a prepared frame to the radiosity solver: the frame's static triangles become
// radiosity surfaces (one per object and material), the solution is computed once per distinct
// scene (a process-wide cache keyed by the solution hash), and a view of it is attached for
// the `radiosity` and `hybrid` integrators.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "renderer/prepared_frame.h"
#include "renderer/radiosity/radiosity_point_light.h"
#include "renderer/radiosity/radiosity_settings.h"
#include "renderer/radiosity/radiosity_surface.h"

namespace tessera {

// Where each (object, primitive) of the frame went in the radiosity input.
struct RadiosityTriangleRef {
  int surface = -1;  // -1: not in the solution (moving, or not a triangle)
  int triangle = -1;
  bool swapped = false;  // vertices 1 and 2 exchanged so the front side is the renderer's
};

struct RadiosityInput {
  std::vector<radiosity::RadiositySurface> surfaces;
  std::vector<radiosity::RadiosityPointLight> pointLights;  // point and spot lights
  std::vector<std::vector<RadiosityTriangleRef>> refs;      // [object][primitive]
  bool hasEmitters = false;  // emissive surfaces or point lights to shoot from
};

RadiosityInput radiosityInput(const PreparedFrame& frame);

// Radiosity settings: the scene's, and with `cheap` (the hybrid that `auto` picks for few samples
// per pixel) coarser defaults for the fields it leaves unset: patches of 1/kHybridPatchDivisor
// of the scene's diagonal and a coarse hemicube. An explicit hybrid keeps the accurate defaults.
inline constexpr double kHybridPatchDivisor = 8.0;
inline constexpr int kHybridHemicubeResolution = 32;
inline constexpr double kHybridShootingThreshold = 0.01;
// `auto` picks the cheap hybrid up to this many samples per pixel, the path tracer above.
inline constexpr uint32_t kAutoHybridMaxSamples = 64;
radiosity::RadiositySettings radiositySettingsFor(const v1::RadiositySettings& proto, bool cheap,
                                                  const RadiosityInput& input);

// Decides whether the frame uses radiosity (an explicit radiosity/hybrid integrator, or "auto"
// with diffuse surfaces and area emitters), solves and attaches it, and notes the decision and
// the solve's report in the frame's plan.
// Optional views of the progressive solve after every `every` shots, as the seed shows the
// scene after each step: `show` is called with the frame temporarily set to display the
// partial solution through the camera (the `radiosity` integrator), and the shot count.
struct RadiositySnapshots {
  int64_t every = 0;
  std::function<void(const PreparedFrame& frame, int64_t shots)> show;
};

void prepareRadiosity(PreparedFrame& frame, const RadiositySnapshots* snapshots = nullptr);

// kEstimate decides as kSolve does but only meshes the scene and notes the solve's expected
// cost in the plan (`tessera plan`): no radiosity is attached.
enum class RadiosityMode { kSolve, kEstimate };
void prepareRadiosity(PreparedFrame& frame, RadiosityMode mode,
                      const RadiositySnapshots* snapshots = nullptr);

}  // namespace tessera
