#include "renderer/textures/cylindrical_mapping.h"

#include <cmath>
#include <numbers>

namespace tessera::textures {

SurfaceParameterization CylindricalMapping::parameterize(const Imath::V3f& objectPoint) const {
  const Imath::V3f local = frame_.toLocal(objectPoint);
  float u = std::atan2(local.y, local.x);
  if (u < 0.0f) u += 2.0f * std::numbers::pi_v<float>;
  const float rho = std::sqrt(local.x * local.x + local.y * local.y);
  SurfaceParameterization result;
  result.uv = {u, local.z};
  result.dPdu = frame_.directionToObject({-rho * std::sin(u), rho * std::cos(u), 0.0f});
  result.dPdv = frame_.z;
  return result;
}

Imath::V3f CylindricalMapping::surfacePoint(const Imath::V2f& uv) const {
  return frame_.toObject({radius_ * std::cos(uv.x), radius_ * std::sin(uv.x), uv.y});
}

}  // namespace tessera::textures
