#include "renderer/textures/texture_mappings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {

SurfaceParameterization PlanarMapping::parameterize(const Imath::V3f& objectPoint) const {
  const Imath::V3f local = frame_.toLocal(objectPoint);
  return {{local.x, local.y}, frame_.x, frame_.y};
}

Imath::V3f PlanarMapping::surfacePoint(const Imath::V2f& uv) const {
  return frame_.toObject({uv.x, uv.y, 0.0f});
}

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

SurfaceParameterization parameterizeTriangle(const UvTriangle& tri, float b1, float b2) {
  const float b0 = 1.0f - b1 - b2;
  SurfaceParameterization result;
  result.uv = tri.uvs[0] * b0 + tri.uvs[1] * b1 + tri.uvs[2] * b2;
  const Imath::V2f duv1 = tri.uvs[1] - tri.uvs[0], duv2 = tri.uvs[2] - tri.uvs[0];
  const Imath::V3f dp1 = tri.positions[1] - tri.positions[0];
  const Imath::V3f dp2 = tri.positions[2] - tri.positions[0];
  const float det = duv1.x * duv2.y - duv1.y * duv2.x;
  if (std::fabs(det) > 1e-12f) {
    // dp1 = du1 dPdu + dv1 dPdv, dp2 = du2 dPdu + dv2 dPdv, solved for dPdu and dPdv.
    const float inv = 1.0f / det;
    result.dPdu = (dp1 * duv2.y - dp2 * duv1.y) * inv;
    result.dPdv = (dp2 * duv1.x - dp1 * duv2.x) * inv;
    return result;
  }
  const Imath::V3f n = dp1.cross(dp2);
  if (n.length() == 0.0f) return result;
  const Imath::V3f unitN = n.normalized();
  const Imath::V3f helper =
      std::fabs(unitN.x) > 0.9f ? Imath::V3f(0.0f, 1.0f, 0.0f) : Imath::V3f(1.0f, 0.0f, 0.0f);
  result.dPdu = unitN.cross(helper).normalized();
  result.dPdv = unitN.cross(result.dPdu);
  return result;
}

std::unique_ptr<TextureMapping> makeTextureMapping(const MappingParameters& p,
                                                   const std::string& owner) {
  if (p.linear.uScale == 0.0f || p.linear.vScale == 0.0f)
    throw TextureError(fmt::format("{}: mapping u_scale and v_scale must not be 0, got {} and {}",
                                   owner, p.linear.uScale, p.linear.vScale));
  if (p.kind == MappingKind::kUv) return nullptr;
  MappingFrame frame;
  try {
    frame = MappingFrame::fromAxis(p.origin, p.axis, p.reference);
  } catch (const TextureError& e) {
    throw TextureError(fmt::format("{}: {}", owner, e.what()));
  }
  if (p.kind == MappingKind::kPlanar) return std::make_unique<PlanarMapping>(frame);
  if (!(p.radius > 0.0f))
    throw TextureError(fmt::format("{}: mapping radius must be > 0, got {}", owner, p.radius));
  if (p.kind == MappingKind::kCylindrical)
    return std::make_unique<CylindricalMapping>(frame, p.radius);
  return std::make_unique<SphericalMapping>(frame, p.radius);
}

}  // namespace tessera::textures
