#pragma once
// Builds the projection mapping a material asks for (fields as in tessera.v1.TextureMapping).
// MAPPING_UV has no projection: the mesh's own (u, v) are used, so the factory returns null.
#include <Imath/ImathVec.h>

#include <memory>
#include <string>

#include "renderer/textures/texture_mapping.h"

namespace tessera::textures {

enum class MappingKind { kUv, kPlanar, kCylindrical, kSpherical };

struct MappingParameters {
  MappingKind kind = MappingKind::kUv;
  Imath::V3f origin{0.0f, 0.0f, 0.0f};
  Imath::V3f axis{0.0f, 0.0f, 1.0f};
  Imath::V3f reference{1.0f, 0.0f, 0.0f};
  float radius = 1.0f;
  LinearTextureMap linear;
};

// Throws TextureError naming `owner` for a zero or parallel axis/reference, a radius that is
// not > 0 (cylinder, sphere), or a zero u_scale / v_scale.
std::unique_ptr<TextureMapping> makeTextureMapping(const MappingParameters& parameters,
                                                   const std::string& owner);

}  // namespace tessera::textures
