#include "renderer/surface_detail.h"

#include <fmt/format.h>

#include "renderer/proto_conversions.h"
#include "renderer/scene_error.h"
#include "renderer/textures/texture_error.h"
#include "renderer/textures/texture_mappings.h"

namespace tessera {
namespace {

textures::ProceduralParameters proceduralParameters(const v1::ProceduralTexture& p) {
  textures::ProceduralParameters out;
  switch (p.kind()) {
    case v1::ProceduralTexture::PROCEDURAL_WOOD:
      out.kind = textures::ProceduralKind::kWood;
      break;
    case v1::ProceduralTexture::PROCEDURAL_MARBLE:
      out.kind = textures::ProceduralKind::kMarble;
      break;
    case v1::ProceduralTexture::PROCEDURAL_CHECKER_2D:
      out.kind = textures::ProceduralKind::kChecker2D;
      break;
    case v1::ProceduralTexture::PROCEDURAL_CHECKER_3D:
      out.kind = textures::ProceduralKind::kChecker3D;
      break;
    case v1::ProceduralTexture::PROCEDURAL_FBM:
      out.kind = textures::ProceduralKind::kFbm;
      break;
    case v1::ProceduralTexture::PROCEDURAL_TURBULENCE:
      out.kind = textures::ProceduralKind::kTurbulence;
      break;
    default:
      out.kind = textures::ProceduralKind::kNone;
  }
  out.colorA = toColor(p.color_a());
  out.colorB = toColor(p.color_b());
  out.frequency = static_cast<float>(p.frequency());
  out.noiseAmplitude = static_cast<float>(p.noise_amplitude());
  if (p.has_noise_frequency()) out.noiseFrequency = static_cast<float>(p.noise_frequency());
  if (p.has_octaves()) out.octaves = static_cast<int>(p.octaves());
  out.seed = p.seed();
  return out;
}

textures::MappingParameters mappingParameters(const v1::TextureMapping& m) {
  textures::MappingParameters out;
  switch (m.kind()) {
    case v1::TextureMapping::MAPPING_PLANAR:
      out.kind = textures::MappingKind::kPlanar;
      break;
    case v1::TextureMapping::MAPPING_CYLINDRICAL:
      out.kind = textures::MappingKind::kCylindrical;
      break;
    case v1::TextureMapping::MAPPING_SPHERICAL:
      out.kind = textures::MappingKind::kSpherical;
      break;
    default:
      out.kind = textures::MappingKind::kUv;
  }
  out.origin = toVec3(m.origin());
  if (m.has_axis()) out.axis = toVec3(m.axis());
  if (m.has_reference()) out.reference = toVec3(m.reference());
  if (m.radius() != 0) out.radius = static_cast<float>(m.radius());
  if (m.has_u_scale()) out.linear.uScale = static_cast<float>(m.u_scale());
  out.linear.uOffset = static_cast<float>(m.u_offset());
  if (m.has_v_scale()) out.linear.vScale = static_cast<float>(m.v_scale());
  out.linear.vOffset = static_cast<float>(m.v_offset());
  return out;
}

}  // namespace

bool wantsSurfaceDetail(const v1::Material& m) {
  return !m.map_kd().empty() || !m.map_ks().empty() || !m.map_ns().empty() || !m.bump().empty() ||
         !m.normal_map().empty() ||
         m.procedural().kind() != v1::ProceduralTexture::PROCEDURAL_NONE ||
         m.procedural_bump().kind() != v1::ProceduralTexture::PROCEDURAL_NONE ||
         m.has_anisotropic();
}

SurfaceDetail makeSurfaceDetail(const v1::Material& m, const std::string& owner,
                                const TexturePathResolver& resolve,
                                const std::function<textures::ImageTextures&()>& textures) {
  SurfaceDetail d;
  std::string field;  // the field being built, for messages
  const std::string materialName = owner.empty() ? m.name() : owner;
  try {
    auto open = [&](const std::string& path, const char* fieldName, const char* slot,
                    textures::TextureEncoding encoding) {
      field = fieldName;
      if (path.empty()) return textures::TextureId{};
      std::filesystem::path file = resolve(path, fieldName);
      return textures().load(file, m.name(), slot, encoding);
    };
    d.diffuseMap = open(m.map_kd(), "map_kd", "map_Kd", textures::TextureEncoding::kColor);
    d.specularMap = open(m.map_ks(), "map_ks", "map_Ks", textures::TextureEncoding::kColor);
    d.shininessMap = open(m.map_ns(), "map_ns", "map_Ns", textures::TextureEncoding::kData);
    d.bumpMap = open(m.bump(), "bump", "bump", textures::TextureEncoding::kData);
    d.normalMap =
        open(m.normal_map(), "normal_map", "normal_map", textures::TextureEncoding::kData);
    field = "mapping";
    textures::MappingParameters mapping = mappingParameters(m.mapping());
    d.linear = mapping.linear;
    d.mapping = textures::makeTextureMapping(mapping, fmt::format("material '{}'", m.name()));
    if (d.linear.uScale == 0 || d.linear.vScale == 0)
      throw TextureError("mapping u_scale and v_scale must not be 0");
    field = "procedural";
    if (m.procedural().kind() != v1::ProceduralTexture::PROCEDURAL_NONE) {
      textures::ProceduralParameters p = proceduralParameters(m.procedural());
      d.procedural.emplace(p, fmt::format("material '{}' procedural", m.name()));
      d.proceduralMean = (p.colorA + p.colorB) * 0.5f;
    }
    field = "procedural_bump";
    if (m.procedural_bump().kind() != v1::ProceduralTexture::PROCEDURAL_NONE && !d.bumpMap.valid())
      d.proceduralBump.emplace(proceduralParameters(m.procedural_bump()),
                               fmt::format("material '{}' procedural_bump", m.name()));
    field = "bump_scale";
    if (m.has_bump_scale()) {
      if (!std::isfinite(m.bump_scale())) throw TextureError("bump_scale must be a finite number");
      d.bumpScale = static_cast<float>(m.bump_scale());
    }
    field = "anisotropic";
    if (m.has_anisotropic()) {
      const auto& a = m.anisotropic();
      textures::AnisotropicGlossParameters p;
      p.exponentU = static_cast<float>(a.exponent_u());
      p.exponentV = static_cast<float>(a.exponent_v());
      p.specular = toColor(m.specular());
      // Constructing the lobe once validates the exponents, so rendering never throws.
      textures::AnisotropicGlossLobe check(p, textures::TangentFrame{});
      d.anisotropic = p;
      d.grainSource = a.grain_source();
      d.grainDirection = toVec3(a.grain_direction());
      d.grainCenter = toVec3(a.grain_center());
      if (d.grainSource == v1::AnisotropicGloss::GRAIN_DIRECTION && d.grainDirection.length() == 0)
        throw TextureError("grain_direction must not be the zero vector for GRAIN_DIRECTION");
    }
  } catch (const TextureError& e) {
    throw SceneError(fmt::format("{}.{}: {}", materialName, field, e.what()));
  }
  return d;
}

}  // namespace tessera
