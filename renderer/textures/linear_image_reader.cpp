#include "renderer/textures/linear_image_reader.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <system_error>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {
namespace {

// 8- and 16-bit integer files without an explicit linear tag are display-encoded in practice
// (PNG, JPEG, TGA); float files (EXR, HDR) are linear.
bool isDisplayEncoded(const OIIO::ImageSpec& spec) {
  const std::string colorSpace = spec.get_string_attribute("oiio:ColorSpace");
  if (!colorSpace.empty()) {
    return OIIO::Strutil::iequals(colorSpace, "sRGB") ||
           OIIO::Strutil::istarts_with(colorSpace, "srgb") ||
           OIIO::Strutil::iequals(colorSpace, "GammaCorrected2.2");
  }
  return spec.format.basetype == OIIO::TypeDesc::UINT8 ||
         spec.format.basetype == OIIO::TypeDesc::UINT16;
}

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

  auto input = OIIO::ImageInput::open(file.string());
  if (!input) {
    throw TextureError(fmt::format("{}: texture file '{}' cannot be read as an image: {}", owner,
                                   file.string(), OIIO::geterror()));
  }
  const OIIO::ImageSpec spec = input->spec();
  LinearImage result;
  result.fileIsMipmapped = spec.tile_width > 0 && input->seek_subimage(0, 1);
  result.storedFormat = spec.format;
  input->close();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw TextureError(fmt::format("{}: texture file '{}' has no pixels ({} x {}, {} channels)",
                                   owner, file.string(), spec.width, spec.height, spec.nchannels));

  OIIO::ImageBuf source(file.string());
  const int channels = std::min(spec.nchannels, 4);
  if (!source.read(0, 0, 0, channels, true, OIIO::TypeDesc::FLOAT)) {
    throw TextureError(fmt::format("{}: texture file '{}' cannot be decoded: {}", owner,
                                   file.string(), source.geterror()));
  }
  result.pixels = std::move(source);
  if (encoding == TextureEncoding::kColor && isDisplayEncoded(spec)) {
    // Alpha stays linear coverage; only colour channels are decoded.
    const int colorChannels = channels == 4 || channels == 2 ? channels - 1 : channels;
    for (OIIO::ImageBuf::Iterator<float> it(result.pixels); !it.done(); ++it)
      for (int c = 0; c < colorChannels; ++c) it[c] = srgbToLinear(it[c]);
    result.wasDecodedFromSrgb = true;
  }
  return result;
}

}  // namespace tessera::textures
