#pragma once
// Warps from the unit square to shapes and directions, each with its density.
#include "renderer/util/math.h"

namespace tessera {

// Uniform on the unit disk, area-preserving concentric map (Shirley-Chiu): keeps strata compact.
inline Vec2 sampleUnitDiskConcentric(Vec2 u) {
  float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
  if (ox == 0.0f && oy == 0.0f) return Vec2(0, 0);
  float r, theta;
  if (std::fabs(ox) > std::fabs(oy)) {
    r = ox;
    theta = (kPi / 4.0f) * (oy / ox);
  } else {
    r = oy;
    theta = kPi / 2.0f - (kPi / 4.0f) * (ox / oy);
  }
  return Vec2(r * std::cos(theta), r * std::sin(theta));
}

// Cosine-weighted hemisphere about +z; pdf = cos(theta) / pi.
inline Vec3 sampleCosineHemisphere(Vec2 u) {
  Vec2 d = sampleUnitDiskConcentric(u);
  float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return Vec3(d.x, d.y, z);
}

// Directions about +z with density (n + 1) / (2 pi) cos^n(alpha): the Phong lobe, sampled exactly.
inline Vec3 samplePhongLobe(Vec2 u, float exponent) {
  float cosA = std::pow(1.0f - u.x, 1.0f / (exponent + 1.0f));
  float sinA = std::sqrt(std::max(0.0f, 1.0f - cosA * cosA));
  float phi = 2.0f * kPi * u.y;
  return Vec3(sinA * std::cos(phi), sinA * std::sin(phi), cosA);
}
inline float phongLobePdf(float cosAlpha, float exponent) {
  return cosAlpha <= 0.0f ? 0.0f
                          : (exponent + 1.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent);
}

// Uniform within a cone of half-angle acos(cosMax) about +z; pdf = 1 / (2 pi (1 - cosMax)).
inline Vec3 sampleUniformCone(Vec2 u, float cosMax) {
  float cosT = 1.0f - u.x * (1.0f - cosMax);
  float sinT = std::sqrt(std::max(0.0f, 1.0f - cosT * cosT));
  float phi = 2.0f * kPi * u.y;
  return Vec3(sinT * std::cos(phi), sinT * std::sin(phi), cosT);
}

// Uniform on a triangle: barycentrics (b1, b2) by the square-root map (area-preserving).
inline Vec2 sampleTriangleBarycentrics(Vec2 u) {
  float su = std::sqrt(u.x);
  return Vec2(u.y * su, 1.0f - su);  // (b1, b2); b0 = 1 - b1 - b2 = su * (1 - u.y)
}

}  // namespace tessera
