#pragma once
// The texture mappings, one family in one file (as pbrt-v4's textures.h holds its mappings):
// the planar, cylindrical and spherical projections, OBJ (u, v) on triangles, and the factory
// that builds the projection a material asks for. The interface is texture_mapping.h.
#include <Imath/ImathVec.h>

#include <array>
#include <memory>
#include <string>

#include "renderer/textures/mapping_frame.h"
#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

// Planar projection: u and v are the coordinates of the point along the frame's x and y axes
// (the z axis is projected away), in object units.
class PlanarMapping : public TextureMapping {
 public:
  explicit PlanarMapping(const MappingFrame& frame) : frame_(frame) {}
  SurfaceParameterization parameterize(const Imath::V3f& objectPoint) const override;
  // The point of the plane z = 0 (in the frame) with coordinates (u, v).
  Imath::V3f surfacePoint(const Imath::V2f& uv) const override;

 private:
  MappingFrame frame_;
};

// Cylindrical projection, Hearn & Baker's worked example: the cylinder
//   x = r cos u, y = r sin u, z = v   (in the mapping frame)
// so u is the angle about the axis in radians, in [0, 2 pi), measured from the frame's x axis
// towards its y axis, and v the height along the axis in object units. With the linear map
// u = (pi / 2) s, v = t the unit texture square covers a quarter cylinder as in the book.
class CylindricalMapping : public TextureMapping {
 public:
  CylindricalMapping(const MappingFrame& frame, float radius) : frame_(frame), radius_(radius) {}
  // Tangents use the point's own distance from the axis, so footprints stay exact for points
  // slightly off the reference cylinder (tessellated meshes). On the axis, dP/du is zero.
  SurfaceParameterization parameterize(const Imath::V3f& objectPoint) const override;
  Imath::V3f surfacePoint(const Imath::V2f& uv) const override;

 private:
  MappingFrame frame_;
  float radius_;
};

// Spherical projection: u is the azimuth about the frame's z axis in [0, 2 pi) (from x towards
// y), v the polar angle from +z in [0, pi]:
//   P = origin + r (sin v cos u, sin v sin u, cos v)   (in the mapping frame).
class SphericalMapping : public TextureMapping {
 public:
  SphericalMapping(const MappingFrame& frame, float radius) : frame_(frame), radius_(radius) {}
  // Tangents use the point's own distance from the origin; at the poles dP/du is zero.
  SurfaceParameterization parameterize(const Imath::V3f& objectPoint) const override;
  Imath::V3f surfacePoint(const Imath::V2f& uv) const override;

 private:
  MappingFrame frame_;
  float radius_;
};

// OBJ texture coordinates: a triangle's vertices carry (u, v); inside, (u, v) interpolate
// barycentrically and the tangents dP/du, dP/dv are constant per triangle, found by inverting
// the 2x2 system that relates the edges in position to the edges in (u, v) (as pbrt does).
struct UvTriangle {
  std::array<Imath::V3f, 3> positions;
  std::array<Imath::V2f, 3> uvs;
};

// (b1, b2): barycentric coordinates of the hit (Embree's u, v): P = (1-b1-b2) P0 + b1 P1 + b2 P2.
// Triangles with degenerate (u, v) get tangents from an arbitrary frame around the geometric
// normal, so shading still works, and a zero footprint never divides by zero.
SurfaceParameterization parameterizeTriangle(const UvTriangle& triangle, float b1, float b2);

// Builds the projection mapping a material asks for (fields as in tessera.v1.TextureMapping).
// MAPPING_UV has no projection: the mesh's own (u, v) are used, so the factory returns null.
enum class MappingKind { kUv, kPlanar, kCylindrical, kSpherical };

struct MappingParameters {
  MappingKind kind = MappingKind::kUv;
  Imath::V3f origin{0.0f, 0.0f, 0.0f};
  Imath::V3f axis{0.0f, 0.0f, 1.0f};
  Imath::V3f reference{1.0f, 0.0f, 0.0f};
  float radius = 1.0f;
  LinearTextureMap linear;
};

// Throws TextureError naming `owner` for a zero or parallel axis/reference, a radius that is
// not > 0 (cylinder, sphere), or a zero u_scale / v_scale.
std::unique_ptr<TextureMapping> makeTextureMapping(const MappingParameters& parameters,
                                                   const std::string& owner);

}  // namespace tessera::textures
