#pragma once
// The ImageLibrary of the tessera_oiio module: OpenImageIO's ImageInput / ImageBuf.
#include "renderer/textures/image_library.h"

namespace tessera::textures {

class OiioImageLibrary : public ImageLibrary {
 public:
  DecodedImage read(const std::string& file, const std::string& owner) override;
  std::unique_ptr<TextureCache> createTextureCache(float maxMegabytes) override;
};

}  // namespace tessera::textures
