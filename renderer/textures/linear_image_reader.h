#pragma once
// Reads a texture or environment image into linear float RGB(A), the one place where files
// become pixels. Colour images stored display-encoded (8/16-bit PNG, JPEG, or files tagged
// sRGB) are decoded to linear so that filtering, mip-map averages and mean albedos are
// physically right; data images (bump heights, normal maps, roughness) are left untouched.
#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <string>

namespace tessera::textures {

enum class TextureEncoding {
  kColor,  // reflectances, radiance: decode sRGB where the file is display-encoded
  kData,   // heights, normals, exponents: values as stored
};

struct LinearImage {
  OIIO::ImageBuf pixels;  // float, the file's channels (at most 4)
  bool wasDecodedFromSrgb = false;
  bool fileIsMipmapped = false;  // tiled with several MIP levels (e.g. made by maketx)
  OIIO::TypeDesc storedFormat;   // the file's own pixel type (UINT8, HALF, FLOAT, ...)
};

// Throws TextureError "<owner>: texture file '<file>' ..." when the file is missing, cannot be
// read, or has no pixels. `owner` names who asked for it, e.g. "material 'brass' map_Kd".
LinearImage readLinearImage(const std::filesystem::path& file, const std::string& owner,
                            TextureEncoding encoding);

}  // namespace tessera::textures
