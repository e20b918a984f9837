#include "renderer/textures/spherical_mapping.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera::textures {

SurfaceParameterization SphericalMapping::parameterize(const Imath::V3f& objectPoint) const {
  const Imath::V3f local = frame_.toLocal(objectPoint);
  const float r = local.length();
  float u = std::atan2(local.y, local.x);
  if (u < 0.0f) u += 2.0f * std::numbers::pi_v<float>;
  const float v = r > 0.0f ? std::acos(std::clamp(local.z / r, -1.0f, 1.0f)) : 0.0f;
  const float sinU = std::sin(u), cosU = std::cos(u), sinV = std::sin(v), cosV = std::cos(v);
  SurfaceParameterization result;
  result.uv = {u, v};
  result.dPdu = frame_.directionToObject({-r * sinV * sinU, r * sinV * cosU, 0.0f});
  result.dPdv = frame_.directionToObject({r * cosV * cosU, r * cosV * sinU, -r * sinV});
  return result;
}

Imath::V3f SphericalMapping::surfacePoint(const Imath::V2f& uv) const {
  const float sinV = std::sin(uv.y);
  return frame_.toObject(
      {radius_ * sinV * std::cos(uv.x), radius_ * sinV * std::sin(uv.x), radius_ * std::cos(uv.y)});
}

}  // namespace tessera::textures
