#pragma once
// Frame mapping's anisotropic gloss: the specular lobe of Ashikhmin and Shirley (2000),
// oriented in a tangent frame (T, B, N) along a grain (brushed metal, satin, wood). The half
// vector h has the density
//   p_h(h) = sqrt((nu + 1)(nv + 1)) / (2 pi) (n.h)^(nu cos^2 phi + nv sin^2 phi),
// which integrates to exactly 1 over the hemisphere, and the BRDF is
//   f(wo, wi) = p_h(h) F(wi.h) / (4 (wi.h) max(n.wo, n.wi)),
// with Schlick's Fresnel F from the normal-incidence reflectance. Because
//   f cos(theta_i) = pdf(wi) F cos(theta_i) / max(cos(theta_o), cos(theta_i)) <= pdf(wi) F,
// the albedo never exceeds max(F) <= 1: the lobe is energy-conserving by construction.
// nu sets how tightly the micro-normals cluster towards T (small nu: wide spread), nv the
// same towards B. Metal brushed along T has scratches whose normals tilt across them, towards
// B, so it has nv < nu and highlights stretched across the brushing direction. All directions
// are in world space, unit length,
// pointing away from the surface.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include "renderer/textures/tangent_frame.h"

namespace tessera::textures {

struct AnisotropicGlossParameters {
  float exponentU = 100.0f;               // nu, along T; >= 0
  float exponentV = 10.0f;                // nv, along B; >= 0
  Imath::C3f specular{0.9f, 0.9f, 0.9f};  // reflectance at normal incidence, each in [0, 1]
};

struct LobeSample {
  Imath::V3f wi{0.0f, 0.0f, 1.0f};
  Imath::C3f value{0.0f, 0.0f, 0.0f};  // f(wo, wi)
  float pdf = 0.0f;                    // solid-angle density of wi; 0 for a failed sample
};

class AnisotropicGlossLobe {
 public:
  // Throws TextureError for negative exponents or reflectance outside [0, 1].
  AnisotropicGlossLobe(const AnisotropicGlossParameters& parameters, const TangentFrame& frame);

  // The BRDF; zero when either direction is below the surface.
  Imath::C3f eval(const Imath::V3f& wo, const Imath::V3f& wi) const;
  // Density (per solid angle over the whole sphere) of `sample` returning wi.
  float pdf(const Imath::V3f& wo, const Imath::V3f& wi) const;
  // Samples h from p_h with (u1, u2) in [0, 1)^2 and reflects wo about it. Directions that
  // land below the surface come back with pdf 0 (their probability is lost, not renormalised,
  // which keeps pdf() exact).
  LobeSample sample(const Imath::V3f& wo, float u1, float u2) const;

 private:
  float halfVectorDensity(const Imath::V3f& localH) const;
  Imath::C3f fresnel(float cosine) const;

  AnisotropicGlossParameters parameters_;
  TangentFrame frame_;
};

}  // namespace tessera::textures
