#include "renderer/textures/anisotropic_gloss_lobe.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {
constexpr float kPi = std::numbers::pi_v<float>;
}

AnisotropicGlossLobe::AnisotropicGlossLobe(const AnisotropicGlossParameters& parameters,
                                           const TangentFrame& frame)
    : parameters_(parameters), frame_(frame) {
  if (!(parameters.exponentU >= 0.0f) || !(parameters.exponentV >= 0.0f))
    throw TextureError(fmt::format(
        "anisotropic gloss: exponents must be >= 0, got exponent_u {} and exponent_v {}",
        parameters.exponentU, parameters.exponentV));
  for (int c = 0; c < 3; ++c)
    if (!(parameters.specular[c] >= 0.0f && parameters.specular[c] <= 1.0f))
      throw TextureError(
          fmt::format("anisotropic gloss: specular reflectance must be in [0, 1], got ({}, {}, {})",
                      parameters.specular.x, parameters.specular.y, parameters.specular.z));
}

float AnisotropicGlossLobe::halfVectorDensity(const Imath::V3f& h) const {
  if (h.z <= 0.0f) return 0.0f;
  const float sin2 = std::max(0.0f, 1.0f - h.z * h.z);
  // cos^2 phi and sin^2 phi from the tangent-plane components; at the pole either is fine.
  const float cos2Phi = sin2 > 0.0f ? h.x * h.x / sin2 : 1.0f;
  const float exponent = parameters_.exponentU * cos2Phi + parameters_.exponentV * (1.0f - cos2Phi);
  const float norm = std::sqrt((parameters_.exponentU + 1.0f) * (parameters_.exponentV + 1.0f));
  return norm / (2.0f * kPi) * std::pow(h.z, exponent);
}

Imath::C3f AnisotropicGlossLobe::fresnel(float cosine) const {
  const float m = std::pow(1.0f - std::clamp(cosine, 0.0f, 1.0f), 5.0f);
  const Imath::C3f& r0 = parameters_.specular;
  return r0 + (Imath::C3f(1.0f) - r0) * m;
}

Imath::C3f AnisotropicGlossLobe::eval(const Imath::V3f& woWorld, const Imath::V3f& wiWorld) const {
  const Imath::V3f wo = frame_.toLocal(woWorld), wi = frame_.toLocal(wiWorld);
  if (wo.z <= 0.0f || wi.z <= 0.0f) return Imath::C3f(0.0f);
  const Imath::V3f sum = wo + wi;
  if (sum.length() == 0.0f) return Imath::C3f(0.0f);
  const Imath::V3f h = sum.normalized();
  const float cosIH = wi.dot(h);
  const float density = halfVectorDensity(h);
  return fresnel(cosIH) * (density / (4.0f * cosIH * std::max(wo.z, wi.z)));
}

float AnisotropicGlossLobe::pdf(const Imath::V3f& woWorld, const Imath::V3f& wiWorld) const {
  const Imath::V3f wo = frame_.toLocal(woWorld), wi = frame_.toLocal(wiWorld);
  const Imath::V3f sum = wo + wi;
  if (sum.length() == 0.0f) return 0.0f;
  const Imath::V3f h = sum.normalized();
  const float cosOH = wo.dot(h);
  if (cosOH <= 0.0f) return 0.0f;
  // Reflection about h maps dw_h to dw_i = 4 (wo.h) dw_h.
  return halfVectorDensity(h) / (4.0f * cosOH);
}

LobeSample AnisotropicGlossLobe::sample(const Imath::V3f& woWorld, float u1, float u2) const {
  const float nu = parameters_.exponentU, nv = parameters_.exponentV;
  // Ashikhmin-Shirley's inversion: phi in the first quadrant from a stretched tangent, then
  // mirrored into the quadrant u1 falls in, so the four quadrants are covered evenly.
  const float quadrantU = u1 * 4.0f;
  const int quadrant = std::min(3, static_cast<int>(quadrantU));
  const float within = quadrantU - static_cast<float>(quadrant);
  float phi = std::atan(std::sqrt((nu + 1.0f) / (nv + 1.0f)) * std::tan(0.5f * kPi * within));
  if (quadrant == 1) phi = kPi - phi;
  if (quadrant == 2) phi = kPi + phi;
  if (quadrant == 3) phi = 2.0f * kPi - phi;
  const float cosPhi = std::cos(phi), sinPhi = std::sin(phi);
  const float exponent = nu * cosPhi * cosPhi + nv * sinPhi * sinPhi;
  const float cosTheta = std::pow(1.0f - u2, 1.0f / (exponent + 1.0f));
  const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
  const Imath::V3f h(sinTheta * cosPhi, sinTheta * sinPhi, cosTheta);

  const Imath::V3f wo = frame_.toLocal(woWorld);
  LobeSample result;
  const float cosOH = wo.dot(h);
  if (wo.z <= 0.0f || cosOH <= 0.0f) return result;
  const Imath::V3f wi = h * (2.0f * cosOH) - wo;
  result.wi = frame_.toWorld(wi);
  if (wi.z <= 0.0f) return result;
  result.pdf = halfVectorDensity(h) / (4.0f * cosOH);
  result.value = fresnel(cosOH) * (halfVectorDensity(h) / (4.0f * cosOH * std::max(wo.z, wi.z)));
  return result;
}

}  // namespace tessera::textures
