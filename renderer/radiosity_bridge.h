#pragma once
// Connects a prepared frame to the radiosity solver: the frame's static triangles become
// radiosity surfaces (one per object and material), the solution is computed once per distinct
// scene (a process-wide cache keyed by the solution hash), and a view of it is attached for
// the `radiosity` and `hybrid` integrators.
#include <functional>
#include <string>
#include <vector>

#include "renderer/prepared_frame.h"
#include "renderer/radiosity/radiosity_point_light.h"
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

}  // namespace tessera
