#include "renderer/textures/checker_texture.h"

#include <cmath>

namespace tessera::textures {
namespace {

bool isOdd(float x) {
  const double f = std::floor(static_cast<double>(x));
  return std::fmod(std::fabs(f), 2.0) == 1.0;
}

// Integral from 0 to x of the square wave that is 0 on [2k, 2k+1) and 1 on [2k+1, 2k+2).
double squareWaveIntegral(double x) {
  const double half = std::floor(x / 2.0);
  const double rest = x - 2.0 * half;  // in [0, 2)
  return half + std::max(0.0, rest - 1.0);
}

// Mean of that square wave over [x - w/2, x + w/2].
double squareWaveMean(double x, double w) {
  if (w <= 0.0) return isOdd(static_cast<float>(x)) ? 1.0 : 0.0;
  return (squareWaveIntegral(x + 0.5 * w) - squareWaveIntegral(x - 0.5 * w)) / w;
}

}  // namespace

float CheckerTexture::weight2D(float s, float t) const {
  const float n = parameters_.squaresPerUnit;
  return isOdd(n * s) != isOdd(n * t) ? 1.0f : 0.0f;
}

float CheckerTexture::filteredWeight2D(float s, float t, float ds, float dt) const {
  const double n = parameters_.squaresPerUnit;
  // Parity of the sum = XOR of the two square waves; with means a, b of the independent
  // box integrals over s and t the mean of the XOR is a (1 - b) + b (1 - a).
  const double a = squareWaveMean(n * s, n * std::fabs(ds));
  const double b = squareWaveMean(n * t, n * std::fabs(dt));
  return static_cast<float>(a * (1.0 - b) + b * (1.0 - a));
}

float CheckerTexture::weight3D(const Imath::V3f& p) const {
  const float n = parameters_.squaresPerUnit;
  const int parity = (isOdd(n * p.x) ? 1 : 0) + (isOdd(n * p.y) ? 1 : 0) + (isOdd(n * p.z) ? 1 : 0);
  return (parity & 1) ? 1.0f : 0.0f;
}

Imath::C3f CheckerTexture::evaluate2D(float s, float t, float ds, float dt) const {
  const float w = filteredWeight2D(s, t, ds, dt);
  return parameters_.even * (1.0f - w) + parameters_.odd * w;
}

Imath::C3f CheckerTexture::evaluate3D(const Imath::V3f& p) const {
  const float w = weight3D(p);
  return parameters_.even * (1.0f - w) + parameters_.odd * w;
}

}  // namespace tessera::textures
