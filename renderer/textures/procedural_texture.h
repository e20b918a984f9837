#pragma once
// One procedural texture chosen at scene load: the seed's solid textures (wood, marble, 3-D
// checker), the 2-D checker over texture coordinates, and plain fBm / turbulence, behind one
// small value type so a material can hold "its" procedural without a class hierarchy. Fields
// mirror tessera.v1.ProceduralTexture one to one, so the scene loader copies them across.
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <string>

#include "renderer/textures/checker_texture.h"
#include "renderer/textures/marble_texture.h"
#include "renderer/textures/perlin_noise.h"
#include "renderer/textures/texture_footprint.h"
#include "renderer/textures/wood_texture.h"

namespace tessera::textures {

enum class ProceduralKind { kNone, kWood, kMarble, kChecker2D, kChecker3D, kFbm, kTurbulence };

struct ProceduralParameters {
  ProceduralKind kind = ProceduralKind::kNone;
  Imath::C3f colorA{1.0f, 1.0f, 1.0f};  // wood early, marble base, checker even, noise low
  Imath::C3f colorB{0.0f, 0.0f, 0.0f};  // wood late, marble vein, checker odd, noise high
  float frequency = 1.0f;               // rings / veins / squares per unit; > 0
  float noiseAmplitude = 0.0f;          // wood radial wobble, marble phase turbulence
  float noiseFrequency = 2.0f;          // spatial frequency of the noise (all noisy kinds)
  int octaves = 5;                      // marble, fBm, turbulence; >= 1
  uint64_t seed = 0;
};

class ProceduralTexture {
 public:
  // Throws TextureError naming `owner` (e.g. "material 'oak' procedural") for a frequency
  // that is not > 0 or octaves outside [1, 16].
  ProceduralTexture(const ProceduralParameters& parameters, const std::string& owner);

  // Blend weight of colorB in [0, 1]: solids and noise read the object-space point, the 2-D
  // checker reads (s, t) and is box-filtered over the footprint. fBm maps [-1, 1] to [0, 1].
  float weight(const Imath::V3f& objectPoint, const Imath::V2f& st,
               const TextureFootprint& footprint = {}) const;
  Imath::C3f color(const Imath::V3f& objectPoint, const Imath::V2f& st,
                   const TextureFootprint& footprint = {}) const;
  ProceduralKind kind() const { return parameters_.kind; }

 private:
  ProceduralParameters parameters_;
  PerlinNoise noise_;
  WoodTexture wood_;
  MarbleTexture marble_;
  CheckerTexture checker_;
};

}  // namespace tessera::textures
