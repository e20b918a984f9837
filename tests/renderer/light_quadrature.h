#pragma once
// Brute-force quadrature over the directions in which a point sees a light, the reference of
// the light-density and MIS tests: the sum of g(q, wi) d(omega) over a fine grid of the light.
#include <cmath>

#include "renderer/lights.h"
#include "renderer/util/math.h"

namespace tessera::testing {

// Over a planar light's surface (cells of its area-preserving map; only its emitting side).
template <class G>
double integrateOverPlanarLight(const PlanarShape& shape, bool twoSided, const Vec3& p, G g,
                                int n = 400) {
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Vec3 q = shape.pointAt(Vec2((i + 0.5f) / n, (j + 0.5f) / n));
      Vec3 d = q - p;
      double dist2 = d.length2();
      Vec3 wi = d / static_cast<float>(std::sqrt(dist2));
      double cosL = -wi.dot(shape.normal);
      if (twoSided) cosL = std::fabs(cosL);
      if (cosL <= 0) continue;
      sum += g(q, wi) * cosL / dist2 * shape.area / (double(n) * n);
    }
  return sum;
}

// Over the cone of directions a sphere subtends from `p` (outside it).
template <class G>
double integrateOverSphereLight(const Vec3& centre, float radius, const Vec3& p, G g, int n = 400) {
  Vec3 d = centre - p;
  double dist2 = d.length2();
  double cosMax = std::sqrt(1 - radius * radius / dist2);
  Frame frame = Frame::fromNormal(d / static_cast<float>(std::sqrt(dist2)));
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double cosT = 1 - (i + 0.5) / n * (1 - cosMax);
      double sinT = std::sqrt(std::max(0.0, 1 - cosT * cosT));
      double phi = 2 * M_PI * (j + 0.5) / n;
      Vec3 wi =
          frame.toWorld(Vec3(static_cast<float>(sinT * std::cos(phi)),
                             static_cast<float>(sinT * std::sin(phi)), static_cast<float>(cosT)));
      double b = wi.dot(d);
      double t = b - std::sqrt(std::max(0.0, b * b - (dist2 - radius * radius)));
      sum += g(p + wi * static_cast<float>(t), wi);
    }
  return sum * 2 * M_PI * (1 - cosMax) / (double(n) * n);
}

}  // namespace tessera::testing
