#pragma once
// OBJ texture coordinates: a triangle's vertices carry (u, v); inside, (u, v) interpolate
// barycentrically and the tangents dP/du, dP/dv are constant per triangle, found by inverting
// the 2x2 system that relates the edges in position to the edges in (u, v) (as pbrt does).
#include <Imath/ImathVec.h>

#include <array>

#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

struct UvTriangle {
  std::array<Imath::V3f, 3> positions;
  std::array<Imath::V2f, 3> uvs;
};

// (b1, b2): barycentric coordinates of the hit (Embree's u, v): P = (1-b1-b2) P0 + b1 P1 + b2 P2.
// Triangles with degenerate (u, v) get tangents from an arbitrary frame around the geometric
// normal, so shading still works, and a zero footprint never divides by zero.
SurfaceParameterization parameterizeTriangle(const UvTriangle& triangle, float b1, float b2);

}  // namespace tessera::textures
