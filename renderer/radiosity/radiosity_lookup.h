#pragma once
// Gouraud radiosity at a point of the scene, for the 'radiosity' and 'hybrid' integrators.
// A point is named as the renderer knows it: input surface, input triangle and barycentrics
// (u, v) with point = (1 - u - v) p0 + u p1 + v p2. The patch grid of that triangle is regular
// in (u, v), so the containing patch and its vertex weights follow without any search.
#include <Imath/ImathColor.h>

#include "renderer/radiosity/radiosity_solution.h"
#include "renderer/radiosity/radiosity_surface.h"

namespace tessera::radiosity {

struct RadiositySample {
  int patch = -1;  // -1: nothing there (degenerate triangle, or the back of a one-sided one)
  Imath::C3f radiosity{0.0f, 0.0f, 0.0f};  // B, Gouraud-interpolated
  Imath::C3f indirect{0.0f, 0.0f, 0.0f};   // B - E - B_direct, Gouraud-interpolated
};

// `back` selects the back side (only two-sided surfaces have one). With `withAmbient`, the
// solution's ambient term times the patch reflectivity is added to both values (the power still
// unshot, for an unconverged solve and for one stopped at its threshold alike). Throws
// RadiosityError for a surface or triangle id that the solution does not have; (u, v) outside the
// triangle are clamped onto it.
RadiositySample lookupRadiosity(const RadiositySolution& solution, int surface, int triangle,
                                float u, float v, bool back = false, bool withAmbient = false);

// The same at a world-space point on that triangle of `surface` (the input the solution was
// solved from): the point is projected onto the triangle's plane and its barycentrics computed.
RadiositySample lookupRadiosityAt(const RadiositySolution& solution,
                                  const RadiositySurface& surface, int surfaceIndex, int triangle,
                                  const Imath::V3f& point, bool back = false,
                                  bool withAmbient = false);

// The same on one patch, with barycentrics (w1, w2) on its own vertices 1 and 2.
RadiositySample lookupPatch(const RadiositySolution& solution, int patch, float w1, float w2,
                            bool withAmbient = false);

}  // namespace tessera::radiosity
