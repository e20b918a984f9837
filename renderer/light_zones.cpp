#include "renderer/light_zones.h"

namespace tessera {

LightZones::LightZones(std::span<const Vec3> centres, Vec3 emittingNormal, bool twoSided)
    : normal_(emittingNormal), twoSided_(twoSided) {
  x_.reserve(centres.size());
  y_.reserve(centres.size());
  z_.reserve(centres.size());
  for (const Vec3& c : centres) {
    x_.push_back(c.x);
    y_.push_back(c.y);
    z_.push_back(c.z);
  }
}

// Element by element what the scalar loop computed with Vec3s:
//   d = centre - p; dist2 = max(d.length2(), 1e-30); w = d / sqrt(dist2);
//   cosL = -w.dot(normal) (its absolute value when two-sided); cosS = max(0, w.dot(n)) or 1;
//   weight = max(0, cosL) * cosS / dist2.
// The side and the receiver cosine are template parameters so that the loop has no branch.
template <bool kTwoSided, bool kReceiverCosine>
void LightZones::projectedSolidAngles(const Vec3& p, const Vec3& n,
                                      float* __restrict weights) const {
  const int zones = count();
  const float* __restrict cx = x_.data();
  const float* __restrict cy = y_.data();
  const float* __restrict cz = z_.data();
  const float px = p.x, py = p.y, pz = p.z;
  const float lx = normal_.x, ly = normal_.y, lz = normal_.z;
  const float nx = n.x, ny = n.y, nz = n.z;
  for (int z = 0; z < zones; ++z) {
    const float dx = cx[z] - px, dy = cy[z] - py, dz = cz[z] - pz;
    const float dist2 = std::max(dx * dx + dy * dy + dz * dz, 1e-30f);
    const float length = std::sqrt(dist2);
    const float wx = dx / length, wy = dy / length, wz = dz / length;
    float cosL = -(wx * lx + wy * ly + wz * lz);
    if constexpr (kTwoSided) cosL = std::fabs(cosL);
    float weight = std::max(0.0f, cosL);
    if constexpr (kReceiverCosine) weight = weight * std::max(0.0f, wx * nx + wy * ny + wz * nz);
    weights[z] = weight / dist2;
  }
}

float LightZones::weigh(const Vec3& p, const Vec3& n, float* weights) const {
  const int zones = count();
  if (zones < 1 || zones > kMaxZones) return 0;
  // (Without a receiver normal the cosine was 1, and x * 1 is x: the same bits.)
  const bool receiverCosine = n.length2() > 0;
  if (twoSided_)
    receiverCosine ? projectedSolidAngles<true, true>(p, n, weights)
                   : projectedSolidAngles<true, false>(p, n, weights);
  else
    receiverCosine ? projectedSolidAngles<false, true>(p, n, weights)
                   : projectedSolidAngles<false, false>(p, n, weights);
  float total = 0;
  for (int z = 0; z < zones; ++z) total += weights[z];
  const float floorW = total > 0 ? 0.1f * total / zones : 1.0f;
  for (int z = 0; z < zones; ++z) weights[z] += floorW;
  total = 0;
  for (int z = 0; z < zones; ++z) total += weights[z];
  return total;
}

}  // namespace tessera
