#pragma once
// Small numeric helpers shared by the renderer (vectors are Imath's).
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera {

using Vec3 = Imath::V3f;
using Vec2 = Imath::V2f;
using Color = Imath::C3f;

inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr float kInvPi = 1.0f / kPi;

inline float luminance(const Color& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}
inline float maxComponent(const Color& c) {
  return std::max({c.x, c.y, c.z});
}
inline bool isBlack(const Color& c) {
  return c.x <= 0.0f && c.y <= 0.0f && c.z <= 0.0f;
}
inline bool isFinite(const Color& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
}
inline float maxAbs(const Vec3& v) {
  return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}
inline Vec3 normalizedSafe(const Vec3& v, const Vec3& fallback = Vec3(0, 0, 1)) {
  float l = v.length();
  return l > 0.0f && std::isfinite(l) ? v / l : fallback;
}
inline Vec3 reflect(const Vec3& wo, const Vec3& n) {
  return 2.0f * wo.dot(n) * n - wo;
}

// An orthonormal basis around a unit normal (Duff et al. 2017, branchless).
struct Frame {
  Vec3 t, b, n;
  static Frame fromNormal(const Vec3& n) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float bb = n.x * n.y * a;
    return {Vec3(1.0f + sign * n.x * n.x * a, sign * bb, -sign * n.x),
            Vec3(bb, sign + n.y * n.y * a, -n.y), n};
  }
  Vec3 toLocal(const Vec3& v) const { return Vec3(v.dot(t), v.dot(b), v.dot(n)); }
  Vec3 toWorld(const Vec3& v) const { return t * v.x + b * v.y + n * v.z; }
};

}  // namespace tessera
