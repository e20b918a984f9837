#pragma once
// Solid marble (Hearn & Baker 14-9, after Perlin 1985): veins from a sine of one object-space
// coordinate whose phase is perturbed by turbulence. Evaluated in object space.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include "renderer/textures/perlin_noise.h"

namespace tessera::textures {

struct MarbleParameters {
  Imath::C3f base{0.92f, 0.91f, 0.88f};  // background stone
  Imath::C3f vein{0.25f, 0.25f, 0.30f};  // vein colour
  float stripesPerUnit = 2.0f;           // vein frequency along x
  float turbulenceAmplitude = 4.0f;      // phase perturbation, radians per unit turbulence
  float turbulenceFrequency = 2.0f;      // spatial frequency of the turbulence
  int octaves = 5;
  uint64_t seed = 0;
};

class MarbleTexture {
 public:
  explicit MarbleTexture(const MarbleParameters& parameters);

  // Vein weight in [0, 1]: 0.5 + 0.5 sin(2 pi stripes x + amplitude turbulence(freq p)).
  float veinWeight(const Imath::V3f& objectPoint) const;
  Imath::C3f evaluate(const Imath::V3f& objectPoint) const;

 private:
  MarbleParameters parameters_;
  PerlinNoise noise_;
};

}  // namespace tessera::textures
