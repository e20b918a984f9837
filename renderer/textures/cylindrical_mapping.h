#pragma once
// Cylindrical projection, Hearn & Baker's worked example: the cylinder
//   x = r cos u, y = r sin u, z = v   (in the mapping frame)
// so u is the angle about the axis in radians, in [0, 2 pi), measured from the frame's x axis
// towards its y axis, and v the height along the axis in object units. With the linear map
// u = (pi / 2) s, v = t the unit texture square covers a quarter cylinder as in the book.
#include "renderer/textures/mapping_frame.h"
#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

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

}  // namespace tessera::textures
