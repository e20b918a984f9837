#pragma once
// What the renderer needs from an image library: read a file into float pixels and make a
// filtering texture cache. It lives in a module loaded on first use (image_library_module.h),
// so processes whose scenes have no image files never load OpenImageIO and the hundreds of
// libraries it pulls in. No library types appear here: only plain data crosses the boundary,
// and errors are std::runtime_error.
#include <memory>
#include <string>

#include "renderer/textures/decoded_image.h"
#include "renderer/textures/texture_cache.h"

namespace tessera::textures {

class ImageLibrary {
 public:
  virtual ~ImageLibrary() = default;

  // Reads `file`'s first (at most 4) channels as float. Throws std::runtime_error
  // "<owner>: texture file '<file>' ..." when it is not a readable image or has no pixels.
  virtual DecodedImage read(const std::string& file, const std::string& owner) = 0;
  // A private cache (two scenes never see each other's files) bounded to `maxMegabytes`.
  virtual std::unique_ptr<TextureCache> createTextureCache(float maxMegabytes) = 0;
};

// The module's one exported symbol; it returns null when `interfaceVersion` is not the one it
// was built with (a module from another build) or when it cannot start. Never throws.
inline constexpr int kImageLibraryInterfaceVersion = 1;
inline constexpr const char* kImageLibraryFactorySymbol = "tessera_create_image_library";
using ImageLibraryFactory = ImageLibrary* (*)(int interfaceVersion);

}  // namespace tessera::textures
