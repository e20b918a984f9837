// Ray differentials against finite differences: a camera ray family hitting a unit sphere,
// reflected and refracted. The analytic dP/dx, dR/dx, dT/dx must equal the change of the
// exactly traced neighbouring rays.
#include "renderer/textures/ray_differentials.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::textures {
namespace {

const Imath::V3f kOrigin(0.2f, -0.1f, 3.0f);
// A flat surface's normal does not change (Imath vectors are not zeroed by {}).
const Imath::V3f kNoChange(0.0f, 0.0f, 0.0f);

struct Traced {
  Imath::V3f d, p, n, reflected, refracted;
  float t;
};

// Exact tracing of the ray through image point (x, y) to the unit sphere at the origin.
Traced trace(float x, float y, float eta) {
  Traced r;
  r.d = Imath::V3f(x, y, -1.0f).normalized();
  const float b = kOrigin.dot(r.d), c = kOrigin.dot(kOrigin) - 1.0f;
  r.t = -b - std::sqrt(b * b - c);
  r.p = kOrigin + r.d * r.t;
  r.n = r.p.normalized();
  r.reflected = r.d - r.n * (2.0f * r.d.dot(r.n));
  const float cosI = -r.d.dot(r.n);
  const float cosT = std::sqrt(1.0f - eta * eta * (1.0f - cosI * cosI));
  r.refracted = r.d * eta + r.n * (eta * cosI - cosT);
  return r;
}

void expectNear(const Imath::V3f& a, const Imath::V3f& b, float tolerance, const char* what) {
  EXPECT_LT((a - b).length(), tolerance) << what << ": (" << a.x << ", " << a.y << ", " << a.z
                                         << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

TEST(RayDifferentials, SphereHitReflectionAndRefractionMatchFiniteDifferences) {
  const float eta = 1.0f / 1.5f, h = 1e-3f;
  for (float x0 : {-0.15f, 0.0f, 0.12f}) {
    for (float y0 : {-0.1f, 0.05f}) {
      const Traced at = trace(x0, y0, eta);
      RayDifferential ray;
      ray.dDdx = unitDirectionDifferential({x0, y0, -1}, {1, 0, 0});
      ray.dDdy = unitDirectionDifferential({x0, y0, -1}, {0, 1, 0});
      const auto surface = transferToSurface(ray, at.d, at.t, at.n);
      ASSERT_TRUE(surface.has_value());
      // On a unit sphere centred at the origin n = P, so dN = dP (tangential already).
      const RayDifferential reflected =
          reflectDifferential(ray, at.d, at.n, *surface, surface->dPdx, surface->dPdy);
      const auto refracted =
          refractDifferential(ray, at.d, at.n, eta, *surface, surface->dPdx, surface->dPdy);
      ASSERT_TRUE(refracted.has_value());

      const Traced px = trace(x0 + h, y0, eta), mx = trace(x0 - h, y0, eta);
      const Traced py = trace(x0, y0 + h, eta), my = trace(x0, y0 - h, eta);
      auto fd = [&](const Imath::V3f& plus, const Imath::V3f& minus) {
        return (plus - minus) / (2 * h);
      };
      const float tol = 2e-2f;
      expectNear(ray.dDdx, fd(px.d, mx.d), tol, "dD/dx");
      expectNear(surface->dPdx, fd(px.p, mx.p), tol, "dP/dx");
      expectNear(surface->dPdy, fd(py.p, my.p), tol, "dP/dy");
      expectNear(reflected.dDdx, fd(px.reflected, mx.reflected), tol, "dR/dx");
      expectNear(reflected.dDdy, fd(py.reflected, my.reflected), tol, "dR/dy");
      expectNear(refracted->dDdx, fd(px.refracted, mx.refracted), tol, "dT/dx");
      expectNear(refracted->dDdy, fd(py.refracted, my.refracted), tol, "dT/dy");
      // The differentials are not trivially small: a curved mirror spreads the footprint.
      EXPECT_GT(reflected.dDdx.length(), 2.0f * ray.dDdx.length());
    }
  }
}

TEST(RayDifferentials, FlatMirrorMirrorsTheDifferentialsAndTotalReflectionIsReported) {
  RayDifferential ray;
  ray.dDdx = {0.01f, 0.0f, 0.002f};
  ray.dDdy = {0.0f, 0.01f, -0.003f};
  const Imath::V3f d = Imath::V3f(0.3f, 0.2f, -1.0f).normalized(), n(0, 0, 1);
  const auto surface = transferToSurface(ray, d, 2.0f, n);
  ASSERT_TRUE(surface.has_value());
  EXPECT_NEAR(surface->dPdx.z, 0.0f, 1e-7f);  // stays in the plane
  const RayDifferential r = reflectDifferential(ray, d, n, *surface, kNoChange, kNoChange);
  EXPECT_NEAR((r.dDdx - Imath::V3f(0.01f, 0.0f, -0.002f)).length(), 0.0f, 1e-7f);
  EXPECT_NEAR((r.dDdy - Imath::V3f(0.0f, 0.01f, 0.003f)).length(), 0.0f, 1e-7f);
  // From glass into air at 60 degrees incidence: beyond the critical angle of 41.8 degrees.
  const Imath::V3f grazing(std::sin(1.047f), 0.0f, -std::cos(1.047f));
  EXPECT_FALSE(
      refractDifferential(ray, grazing, n, 1.5f, *surface, kNoChange, kNoChange).has_value());
  // A ray parallel to the plane has no hit differential.
  EXPECT_FALSE(transferToSurface(ray, {1, 0, 0}, 1.0f, n).has_value());
}

}  // namespace
}  // namespace tessera::textures
