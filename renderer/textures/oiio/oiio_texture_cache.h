#pragma once
// The TextureCache of the tessera_oiio module: a private OpenImageIO TextureSystem over the
// tiled mip-maps it opens or makes (ImageBufAlgo::make_texture).
#include <OpenImageIO/texture.h>

#include <vector>

#include "renderer/textures/texture_cache.h"

namespace tessera::textures {

class OiioTextureCache : public TextureCache {
 public:
  explicit OiioTextureCache(float maxMegabytes);
  ~OiioTextureCache() override;
  OiioTextureCache(const OiioTextureCache&) = delete;
  OiioTextureCache& operator=(const OiioTextureCache&) = delete;

  int openTexture(const std::string& file, const std::string& owner) override;
  int makeTexture(const DecodedImage& image, const std::string& source, const std::string& out,
                  const std::string& owner) override;
  bool lookup(int texture, float s, float t, const TextureFootprint& footprint,
              TextureFilter filter, int channels, float* result) const override;

 private:
  int open(const std::string& textureFile, const std::string& source, const std::string& owner);

  OIIO::TextureSystem* system_ = nullptr;
  std::vector<OIIO::TextureSystem::TextureHandle*> handles_;
};

}  // namespace tessera::textures
