#include "renderer/textures/bump_mapping.h"

#include <algorithm>
#include <cmath>

namespace tessera::textures {

Imath::V3f bumpNormal(const Imath::V3f& n, const Imath::V3f& dPdu, const Imath::V3f& dPdv,
                      const HeightGradient& gradient) {
  if (gradient.du == 0.0f && gradient.dv == 0.0f) return n;
  const Imath::V3f unitN = n.normalized();
  Imath::V3f cross = dPdu.cross(dPdv);
  // Orient the unperturbed term like n (mirrored uv layouts and flipped shading normals).
  const float side = cross.dot(unitN) < 0.0f ? -1.0f : 1.0f;
  cross *= side;
  const Imath::V3f bumped =
      cross + side * (gradient.du * unitN.cross(dPdv) - gradient.dv * unitN.cross(dPdu));
  const float length = bumped.length();
  return length > 0.0f ? bumped / length : unitN;
}

HeightGradient heightGradient(const std::function<float(float, float)>& height, float u, float v,
                              float du, float dv, float minimumStep) {
  const float hu = std::max(std::fabs(du), minimumStep);
  const float hv = std::max(std::fabs(dv), minimumStep);
  return {(height(u + hu, v) - height(u - hu, v)) / (2.0f * hu),
          (height(u, v + hv) - height(u, v - hv)) / (2.0f * hv)};
}

HeightGradient solidHeightGradient(const std::function<float(const Imath::V3f&)>& height,
                                   const Imath::V3f& p, const Imath::V3f& dPdu,
                                   const Imath::V3f& dPdv, float du, float dv, float minimumStep) {
  const float hu = std::max(std::fabs(du), minimumStep);
  const float hv = std::max(std::fabs(dv), minimumStep);
  return {(height(p + dPdu * hu) - height(p - dPdu * hu)) / (2.0f * hu),
          (height(p + dPdv * hv) - height(p - dPdv * hv)) / (2.0f * hv)};
}

}  // namespace tessera::textures
