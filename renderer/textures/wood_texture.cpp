#include "renderer/textures/wood_texture.h"

#include <cmath>
#include <numbers>

namespace tessera::textures {

WoodTexture::WoodTexture(const WoodParameters& parameters)
    : parameters_(parameters), noise_(parameters.seed) {}

float WoodTexture::ringWeight(const Imath::V3f& p) const {
  const float radius = std::sqrt(p.x * p.x + p.y * p.y);
  const float perturbed =
      radius + parameters_.noiseAmplitude * noise_.noise(p * parameters_.noiseFrequency);
  return 0.5f +
         0.5f * std::sin(2.0f * std::numbers::pi_v<float> * parameters_.ringsPerUnit * perturbed);
}

Imath::C3f WoodTexture::evaluate(const Imath::V3f& p) const {
  const float w = ringWeight(p);
  return parameters_.earlyWood * (1.0f - w) + parameters_.lateWood * w;
}

}  // namespace tessera::textures
