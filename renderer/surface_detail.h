#pragma once
// A material's surface detail, built once per PreparedFrame from the scene's or the
// MTL's texture fields: image maps (map_Kd, map_Ks, map_Ns, bump, normal map) opened in the
// frame's one textures::ImageTextures, the projection mapping and linear (s, t) map, solid
// textures, a procedural bump field and the anisotropic lobe's grain. Immutable afterwards.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "renderer/textures/anisotropic_gloss_lobe.h"
#include "renderer/textures/image_textures.h"
#include "renderer/textures/linear_texture_map.h"
#include "renderer/textures/procedural_texture.h"
#include "renderer/textures/texture_mapping.h"
#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

struct SurfaceDetail {
  textures::TextureId diffuseMap, specularMap, shininessMap, bumpMap, normalMap;
  std::shared_ptr<const textures::TextureMapping> mapping;  // null: the mesh's own (u, v)
  textures::LinearTextureMap linear;
  std::optional<textures::ProceduralTexture> procedural;  // replaces diffuse
  Color proceduralMean{0, 0, 0};  // its average colour (its two colours blend half and half)
  std::optional<textures::ProceduralTexture> proceduralBump;  // height when bumpMap is unset
  float bumpScale = 1;
  std::optional<textures::AnisotropicGlossParameters> anisotropic;  // replaces Phong
  v1::AnisotropicGloss::GrainSource grainSource = v1::AnisotropicGloss::GRAIN_TEXTURE_U;
  Vec3 grainDirection{1, 0, 0};  // object space
  Vec3 grainCenter{0, 0, 0};     // object space

  bool hasBump() const { return bumpMap.valid() || proceduralBump.has_value(); }
};

// True when the material asks for anything SurfaceDetail models.
bool wantsSurfaceDetail(const v1::Material& material);

// Where a texture path of the material resolves to (checked against the asset root), given the
// path and the field name for messages.
using TexturePathResolver =
    std::function<std::filesystem::path(const std::string& path, const std::string& field)>;

// Opens the material's maps in `textures()` (created on first use) and validates the rest.
// Throws SceneError "<owner>.<field>: ..." naming the file and the material.
SurfaceDetail makeSurfaceDetail(const v1::Material& material, const std::string& owner,
                                const TexturePathResolver& resolve,
                                const std::function<textures::ImageTextures&()>& textures);

}  // namespace tessera
