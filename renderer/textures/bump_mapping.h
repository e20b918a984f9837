#pragma once
// Bump mapping (Blinn 1978; Hearn & Baker 14-9). The surface is displaced along its unit normal
// n by a height b(u, v): P' = P + b n. To first order its normal is
//   N' = P'_u x P'_v = P_u x P_v + b_u (n x P_v) - b_v (n x P_u),
// normalised. Convention: a positive b raises the surface towards n, so a bump whose height
// grows along u tilts the normal towards -P_u. When P_u x P_v points against the shading
// normal (a mirrored parameterization), the result is flipped back to n's side.
#include <Imath/ImathVec.h>

#include <functional>

namespace tessera::textures {

// Partial derivatives of the height function.
struct HeightGradient {
  float du = 0.0f;  // b_u
  float dv = 0.0f;  // b_v
};

// The bumped unit normal. With b_u = b_v = 0 it returns n exactly.
Imath::V3f bumpNormal(const Imath::V3f& n, const Imath::V3f& dPdu, const Imath::V3f& dPdv,
                      const HeightGradient& gradient);

// Central finite differences of `height` at (u, v) with steps du, dv. Take the steps from the
// pixel footprint (e.g. half of |du/dx| + |du/dy|) so the bumps are filtered at the scale they
// are seen at; the steps are clamped below to `minimumStep` so a zero footprint still works.
HeightGradient heightGradient(const std::function<float(float u, float v)>& height, float u,
                              float v, float du, float dv, float minimumStep = 1e-4f);

// The same for a solid (procedural) height field h(P) in object space: b_u and b_v are its
// derivatives along the surface tangents, h(P +- du dP/du) and h(P +- dv dP/dv).
HeightGradient solidHeightGradient(const std::function<float(const Imath::V3f& p)>& height,
                                   const Imath::V3f& p, const Imath::V3f& dPdu,
                                   const Imath::V3f& dPdv, float du, float dv,
                                   float minimumStep = 1e-4f);

}  // namespace tessera::textures
