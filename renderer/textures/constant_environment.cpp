#include "renderer/textures/constant_environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera::textures {

Imath::C3f ConstantEnvironment::radiance(const Imath::V3f&) const {
  return radiance_;
}

EnvironmentSample ConstantEnvironment::sample(float u1, float u2) const {
  // Uniform on the sphere: y = cos(theta) uniform in [-1, 1], azimuth uniform.
  const float y = 1.0f - 2.0f * u1;
  const float r = std::sqrt(std::max(0.0f, 1.0f - y * y));
  const float phi = 2.0f * std::numbers::pi_v<float> * u2;
  return {{r * std::cos(phi), y, r * std::sin(phi)}, radiance_, pdf({0.0f, 1.0f, 0.0f})};
}

float ConstantEnvironment::pdf(const Imath::V3f&) const {
  return 1.0f / (4.0f * std::numbers::pi_v<float>);
}

}  // namespace tessera::textures
