#include "renderer/textures/triangle_uv_mapping.h"

#include <cmath>

namespace tessera::textures {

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

}  // namespace tessera::textures
