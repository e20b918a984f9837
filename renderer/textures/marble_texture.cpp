#include "renderer/textures/marble_texture.h"

#include <cmath>
#include <numbers>

namespace tessera::textures {

MarbleTexture::MarbleTexture(const MarbleParameters& parameters)
    : parameters_(parameters), noise_(parameters.seed) {}

float MarbleTexture::veinWeight(const Imath::V3f& p) const {
  const float phase =
      2.0f * std::numbers::pi_v<float> * parameters_.stripesPerUnit * p.x +
      parameters_.turbulenceAmplitude *
          noise_.turbulence(p * parameters_.turbulenceFrequency, parameters_.octaves);
  return 0.5f + 0.5f * std::sin(phase);
}

Imath::C3f MarbleTexture::evaluate(const Imath::V3f& p) const {
  const float w = veinWeight(p);
  return parameters_.base * (1.0f - w) + parameters_.vein * w;
}

}  // namespace tessera::textures
