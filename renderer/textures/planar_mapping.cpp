#include "renderer/textures/planar_mapping.h"

namespace tessera::textures {

SurfaceParameterization PlanarMapping::parameterize(const Imath::V3f& objectPoint) const {
  const Imath::V3f local = frame_.toLocal(objectPoint);
  return {{local.x, local.y}, frame_.x, frame_.y};
}

Imath::V3f PlanarMapping::surfacePoint(const Imath::V2f& uv) const {
  return frame_.toObject({uv.x, uv.y, 0.0f});
}

}  // namespace tessera::textures
