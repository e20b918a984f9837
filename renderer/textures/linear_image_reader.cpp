#include "renderer/textures/linear_image_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <system_error>

#include "renderer/textures/image_library_module.h"
#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {

// sRGB electro-optical transfer function (IEC 61966-2-1).
float srgbToLinear(float encoded) {
  return encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

LinearImage readLinearImage(const std::filesystem::path& file, const std::string& owner,
                            TextureEncoding encoding) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw TextureError(fmt::format("{}: texture file '{}' does not exist", owner, file.string()));
  if (std::filesystem::is_directory(file, ec))
    throw TextureError(fmt::format("{}: texture file '{}' is a directory, expected an image", owner,
                                   file.string()));

  ImageLibrary* library = nullptr;
  try {
    library = &imageLibrary();
  } catch (const TextureError& e) {
    throw TextureError(
        fmt::format("{}: texture file '{}' cannot be read: {}", owner, file.string(), e.what()));
  }
  LinearImage result;
  try {
    result.image = library->read(file.string(), owner);
  } catch (const std::exception& e) {
    throw TextureError(e.what());  // the module's message names the owner and the file
  }
  if (encoding == TextureEncoding::kColor && result.image.displayEncoded) {
    // Alpha stays linear coverage; only colour channels are decoded.
    const int channels = result.image.channels;
    const int colorChannels = channels == 4 || channels == 2 ? channels - 1 : channels;
    for (size_t i = 0; i < result.image.pixels.size(); i += static_cast<size_t>(channels))
      for (int c = 0; c < colorChannels; ++c)
        result.image.pixels[i + c] = srgbToLinear(result.image.pixels[i + c]);
    result.wasDecodedFromSrgb = true;
  }
  return result;
}

}  // namespace tessera::textures
