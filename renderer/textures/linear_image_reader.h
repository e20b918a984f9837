#pragma once
// Reads a texture or environment image into linear float RGB(A), the one place where files
// become pixels. Colour images stored display-encoded (8/16-bit PNG, JPEG, or files tagged
// sRGB) are decoded to linear so that filtering, mip-map averages and mean albedos are
// physically right; data images (bump heights, normal maps, roughness) are left untouched.
// The file is decoded by the image module (image_library_module.h), loaded on the first call.
#include <filesystem>
#include <string>

#include "renderer/textures/decoded_image.h"

namespace tessera::textures {

enum class TextureEncoding {
  kColor,  // reflectances, radiance: decode sRGB where the file is display-encoded
  kData,   // heights, normals, exponents: values as stored
};

struct LinearImage {
  DecodedImage image;  // float, the file's channels (at most 4); linear after decoding
  bool wasDecodedFromSrgb = false;
};

// Throws TextureError "<owner>: texture file '<file>' ..." when the file is missing, cannot be
// read, or has no pixels, or when the image module cannot be loaded. `owner` names who asked
// for it, e.g. "material 'brass' map_Kd".
LinearImage readLinearImage(const std::filesystem::path& file, const std::string& owner,
                            TextureEncoding encoding);

}  // namespace tessera::textures
