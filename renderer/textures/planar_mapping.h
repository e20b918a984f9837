#pragma once
// Planar projection: u and v are the coordinates of the point along the frame's x and y axes
// (the z axis is projected away), in object units.
#include "renderer/textures/mapping_frame.h"
#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

class PlanarMapping : public TextureMapping {
 public:
  explicit PlanarMapping(const MappingFrame& frame) : frame_(frame) {}
  SurfaceParameterization parameterize(const Imath::V3f& objectPoint) const override;
  // The point of the plane z = 0 (in the frame) with coordinates (u, v).
  Imath::V3f surfacePoint(const Imath::V2f& uv) const override;

 private:
  MappingFrame frame_;
};

}  // namespace tessera::textures
