#pragma once
// Cook's zones of an area light seen from a shading point: each zone's projected solid angle,
// estimated at its centre, plus a floor of a tenth of the mean that keeps every zone reachable
// (so that the zone-weighted light sample stays unbiased). These weights are the light's
// hottest loop (every shadow ray of every bounce weighs every zone), so the centres are kept as
// a structure of arrays and each zone's weight is computed with the same float operations, in
// the same order, as the Vec3 expression it replaced: the loop vectorises (sqrtps and divps
// round exactly as sqrtss and divss) and gives the same bits. The sums stay serial, zone by
// zone, as before.
#include <span>
#include <vector>

#include "renderer/util/math.h"

namespace tessera {

class LightZones {
 public:
  // The most zones a light has (the loader caps them); callers' weight buffers hold this many.
  static constexpr int kMaxZones = 4096;

  // `centres` in zone order; `emittingNormal` unit, the side the light emits to (both sides when
  // `twoSided`).
  LightZones(std::span<const Vec3> centres, Vec3 emittingNormal, bool twoSided);

  int count() const { return static_cast<int>(x_.size()); }
  // Writes the first count() entries of `weights` (floor included) with the zones' weights seen
  // from `p`, whose normal is `n` (zero for none: no receiver cosine), and returns their sum; 0
  // when the zone count is out of range.
  float weigh(const Vec3& p, const Vec3& n, float* weights) const;

 private:
  template <bool kTwoSided, bool kReceiverCosine>
  void projectedSolidAngles(const Vec3& p, const Vec3& n, float* weights) const;

  std::vector<float> x_, y_, z_;  // the zone centres
  Vec3 normal_;
  bool twoSided_;
};

}  // namespace tessera
