#include "renderer/textures/ray_differentials.h"

#include <cmath>

namespace tessera::textures {

Imath::V3f unitDirectionDifferential(const Imath::V3f& unnormalised, const Imath::V3f& dD) {
  const float length = unnormalised.length();
  const Imath::V3f d = unnormalised / length;
  return (dD - d * d.dot(dD)) / length;
}

std::optional<SurfaceDifferential> transferToSurface(const RayDifferential& ray,
                                                     const Imath::V3f& d, float t,
                                                     const Imath::V3f& n) {
  const float dn = d.dot(n);
  if (std::fabs(dn) < 1e-12f) return std::nullopt;
  // P = O + t D with t chosen so that (P - P0).n stays 0: dt = -(dO + t dD).n / (D.n).
  auto transfer = [&](const Imath::V3f& dO, const Imath::V3f& dD) {
    const Imath::V3f moved = dO + dD * t;
    return moved - d * (moved.dot(n) / dn);
  };
  return SurfaceDifferential{transfer(ray.dOdx, ray.dDdx), transfer(ray.dOdy, ray.dDdy)};
}

RayDifferential reflectDifferential(const RayDifferential& ray, const Imath::V3f& d,
                                    const Imath::V3f& n, const SurfaceDifferential& surface,
                                    const Imath::V3f& dNdx, const Imath::V3f& dNdy) {
  const float dn = d.dot(n);
  auto reflect = [&](const Imath::V3f& dD, const Imath::V3f& dN) {
    const float dDotN = dD.dot(n) + d.dot(dN);
    return dD - (n * dDotN + dN * dn) * 2.0f;
  };
  return {surface.dPdx, surface.dPdy, reflect(ray.dDdx, dNdx), reflect(ray.dDdy, dNdy)};
}

std::optional<RayDifferential> refractDifferential(const RayDifferential& ray, const Imath::V3f& d,
                                                   const Imath::V3f& n, float eta,
                                                   const SurfaceDifferential& surface,
                                                   const Imath::V3f& dNdx, const Imath::V3f& dNdy) {
  const float cosI = -d.dot(n);
  const float cosT2 = 1.0f - eta * eta * (1.0f - cosI * cosI);
  if (cosT2 <= 0.0f) return std::nullopt;
  const float cosT = std::sqrt(cosT2);
  const float mu = eta * cosI - cosT;
  auto refract = [&](const Imath::V3f& dD, const Imath::V3f& dN) {
    const float dCosI = -(dD.dot(n) + d.dot(dN));
    // c_t^2 = 1 - eta^2 (1 - c_i^2)  =>  dc_t = eta^2 c_i dc_i / c_t.
    const float dMu = (eta - eta * eta * cosI / cosT) * dCosI;
    return dD * eta + dN * mu + n * dMu;
  };
  return RayDifferential{surface.dPdx, surface.dPdy, refract(ray.dDdx, dNdx),
                         refract(ray.dDdy, dNdy)};
}

}  // namespace tessera::textures
