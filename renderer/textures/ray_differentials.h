#pragma once
// Ray differentials (Igehy 1999), the footprint's source: how a ray's origin and unit
// direction change per step in image x and y, carried to a surface hit and through mirror
// reflection and refraction, so textures seen in mirrors and through glass are filtered too.
// The renderer owns its rays; these are the formulas, on plain vectors.
#include <Imath/ImathVec.h>

#include <optional>

namespace tessera::textures {

struct RayDifferential {
  Imath::V3f dOdx{0.0f, 0.0f, 0.0f}, dOdy{0.0f, 0.0f, 0.0f};  // origin change per image step
  Imath::V3f dDdx{0.0f, 0.0f, 0.0f}, dDdy{0.0f, 0.0f, 0.0f};  // unit-direction change

  // Scales for several samples per pixel: with n samples, 1 / sqrt(n) (pbrt's choice).
  RayDifferential scaled(float factor) const {
    return {dOdx * factor, dOdy * factor, dDdx * factor, dDdy * factor};
  }
};

// Differentials of the unit direction d = D / |D| from those of an unnormalised D (what a
// pinhole camera gives: D = forward + x right + y up).
Imath::V3f unitDirectionDifferential(const Imath::V3f& unnormalised, const Imath::V3f& dD);

// Position change at the hit, dP/dx and dP/dy, for a ray (any origin, unit direction d) that
// hits the tangent plane with normal n at distance t (as in pbrt: intersect the offset rays
// with the tangent plane). Empty when the ray runs parallel to the plane.
struct SurfaceDifferential {
  Imath::V3f dPdx{0.0f, 0.0f, 0.0f}, dPdy{0.0f, 0.0f, 0.0f};
};
std::optional<SurfaceDifferential> transferToSurface(const RayDifferential& ray,
                                                     const Imath::V3f& d, float t,
                                                     const Imath::V3f& n);

// The reflected ray's differentials: origin differentials become dP/dx, dP/dy, direction
// differentials follow from r = d - 2 (d.n) n with the normal's own change dN/dx, dN/dy
// (zero for a flat mirror; for a sphere of radius r, (dP - n (n.dP)) / r).
RayDifferential reflectDifferential(const RayDifferential& ray, const Imath::V3f& d,
                                    const Imath::V3f& n, const SurfaceDifferential& surface,
                                    const Imath::V3f& dNdx, const Imath::V3f& dNdy);

// The refracted ray's differentials for t = eta d + (eta c_i - c_t) n, eta = n_incident /
// n_transmitted, c_i = -d.n > 0 (n faces the incoming ray), c_t = sqrt(1 - eta^2 (1 - c_i^2)).
// Empty on total internal reflection.
std::optional<RayDifferential> refractDifferential(const RayDifferential& ray, const Imath::V3f& d,
                                                   const Imath::V3f& n, float eta,
                                                   const SurfaceDifferential& surface,
                                                   const Imath::V3f& dNdx, const Imath::V3f& dNdy);

}  // namespace tessera::textures
