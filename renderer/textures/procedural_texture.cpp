#include "renderer/textures/procedural_texture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {

const ProceduralParameters& validated(const ProceduralParameters& p, const std::string& owner) {
  if (p.kind != ProceduralKind::kNone && !(p.frequency > 0.0f))
    throw TextureError(fmt::format("{}: frequency must be > 0, got {}", owner, p.frequency));
  if (p.octaves < 1 || p.octaves > 16)
    throw TextureError(fmt::format("{}: octaves must be in [1, 16], got {}", owner, p.octaves));
  return p;
}

WoodParameters woodParameters(const ProceduralParameters& p) {
  WoodParameters w;
  w.earlyWood = p.colorA;
  w.lateWood = p.colorB;
  w.ringsPerUnit = p.frequency;
  w.noiseAmplitude = p.noiseAmplitude;
  w.noiseFrequency = p.noiseFrequency;
  w.seed = p.seed;
  return w;
}

MarbleParameters marbleParameters(const ProceduralParameters& p) {
  MarbleParameters m;
  m.base = p.colorA;
  m.vein = p.colorB;
  m.stripesPerUnit = p.frequency;
  m.turbulenceAmplitude = p.noiseAmplitude;
  m.turbulenceFrequency = p.noiseFrequency;
  m.octaves = p.octaves;
  m.seed = p.seed;
  return m;
}

CheckerParameters checkerParameters(const ProceduralParameters& p) {
  CheckerParameters c;
  c.even = p.colorA;
  c.odd = p.colorB;
  c.squaresPerUnit = p.frequency;
  return c;
}

}  // namespace

ProceduralTexture::ProceduralTexture(const ProceduralParameters& parameters,
                                     const std::string& owner)
    : parameters_(validated(parameters, owner)),
      noise_(parameters.seed),
      wood_(woodParameters(parameters)),
      marble_(marbleParameters(parameters)),
      checker_(checkerParameters(parameters)) {}

float ProceduralTexture::weight(const Imath::V3f& p, const Imath::V2f& st,
                                const TextureFootprint& fp) const {
  switch (parameters_.kind) {
    case ProceduralKind::kNone:
      return 0.0f;
    case ProceduralKind::kWood:
      return wood_.ringWeight(p);
    case ProceduralKind::kMarble:
      return marble_.veinWeight(p);
    case ProceduralKind::kChecker2D:
      return checker_.filteredWeight2D(st.x, st.y, std::fabs(fp.dsdx) + std::fabs(fp.dsdy),
                                       std::fabs(fp.dtdx) + std::fabs(fp.dtdy));
    case ProceduralKind::kChecker3D:
      return checker_.weight3D(p);
    case ProceduralKind::kFbm: {
      // Normalise by the octave sum so the weight stays in [0, 1] for any octave count.
      float bound = 0.0f, amplitude = 1.0f;
      for (int i = 0; i < parameters_.octaves; ++i, amplitude *= 0.5f) bound += amplitude;
      const float f = noise_.fbm(p * parameters_.noiseFrequency, parameters_.octaves);
      return std::clamp(0.5f + 0.5f * f / bound, 0.0f, 1.0f);
    }
    case ProceduralKind::kTurbulence: {
      float bound = 0.0f, amplitude = 1.0f;
      for (int i = 0; i < parameters_.octaves; ++i, amplitude *= 0.5f) bound += amplitude;
      const float t = noise_.turbulence(p * parameters_.noiseFrequency, parameters_.octaves);
      return std::clamp(t / bound, 0.0f, 1.0f);
    }
  }
  return 0.0f;
}

Imath::C3f ProceduralTexture::color(const Imath::V3f& p, const Imath::V2f& st,
                                    const TextureFootprint& fp) const {
  const float w = weight(p, st, fp);
  return parameters_.colorA * (1.0f - w) + parameters_.colorB * w;
}

}  // namespace tessera::textures
