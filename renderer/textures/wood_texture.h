#pragma once
// Solid wood (Hearn & Baker 14-9): concentric growth rings around the object-space z axis,
// made from a sine of the radial distance that noise perturbs so rings wobble like real grain.
// Evaluated in object space, so a cut through the object shows the same rings inside.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include "renderer/textures/perlin_noise.h"

namespace tessera::textures {

struct WoodParameters {
  Imath::C3f earlyWood{0.76f, 0.55f, 0.32f};  // light colour between rings
  Imath::C3f lateWood{0.45f, 0.27f, 0.12f};   // dark colour of a ring
  float ringsPerUnit = 8.0f;                  // ring frequency along the radius
  float noiseAmplitude = 0.05f;               // radial displacement by noise, object units
  float noiseFrequency = 2.0f;                // spatial frequency of that noise
  uint64_t seed = 0;
};

class WoodTexture {
 public:
  explicit WoodTexture(const WoodParameters& parameters);

  // Blend weight of late wood in [0, 1]: 0.5 + 0.5 sin(2 pi rings (r + a noise(f p))),
  // r = sqrt(x^2 + y^2).
  float ringWeight(const Imath::V3f& objectPoint) const;
  Imath::C3f evaluate(const Imath::V3f& objectPoint) const;

 private:
  WoodParameters parameters_;
  PerlinNoise noise_;
};

}  // namespace tessera::textures
