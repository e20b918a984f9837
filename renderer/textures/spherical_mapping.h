#pragma once
// Spherical projection: u is the azimuth about the frame's z axis in [0, 2 pi) (from x towards
// y), v the polar angle from +z in [0, pi]:
//   P = origin + r (sin v cos u, sin v sin u, cos v)   (in the mapping frame).
#include "renderer/textures/mapping_frame.h"
#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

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

}  // namespace tessera::textures
