#include "renderer/textures/oiio/oiio_image_library.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "renderer/textures/oiio/oiio_texture_cache.h"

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

StoredPixelType storedType(const OIIO::TypeDesc& format) {
  switch (format.basetype) {
    case OIIO::TypeDesc::UINT8:
      return StoredPixelType::kUint8;
    case OIIO::TypeDesc::UINT16:
      return StoredPixelType::kUint16;
    case OIIO::TypeDesc::HALF:
      return StoredPixelType::kHalf;
    case OIIO::TypeDesc::FLOAT:
      return StoredPixelType::kFloat;
    default:
      return StoredPixelType::kOther;
  }
}

}  // namespace

DecodedImage OiioImageLibrary::read(const std::string& file, const std::string& owner) {
  auto input = OIIO::ImageInput::open(file);
  if (!input) {
    throw std::runtime_error(fmt::format("{}: texture file '{}' cannot be read as an image: {}",
                                         owner, file, OIIO::geterror()));
  }
  const OIIO::ImageSpec spec = input->spec();
  DecodedImage result;
  result.mipmapped = spec.tile_width > 0 && input->seek_subimage(0, 1);
  result.storedType = storedType(spec.format);
  result.displayEncoded = isDisplayEncoded(spec);
  input->close();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw std::runtime_error(
        fmt::format("{}: texture file '{}' has no pixels ({} x {}, {} channels)", owner, file,
                    spec.width, spec.height, spec.nchannels));

  OIIO::ImageBuf source(file);
  const int channels = std::min(spec.nchannels, 4);
  if (!source.read(0, 0, 0, channels, true, OIIO::TypeDesc::FLOAT)) {
    throw std::runtime_error(
        fmt::format("{}: texture file '{}' cannot be decoded: {}", owner, file, source.geterror()));
  }
  const OIIO::ImageSpec& read = source.spec();
  result.width = read.width;
  result.height = read.height;
  result.channels = read.nchannels;
  result.pixels.resize(static_cast<size_t>(read.width) * static_cast<size_t>(read.height) *
                       static_cast<size_t>(read.nchannels));
  if (!source.get_pixels(source.roi(), OIIO::TypeDesc::FLOAT, result.pixels.data())) {
    throw std::runtime_error(
        fmt::format("{}: texture file '{}' cannot be decoded: {}", owner, file, source.geterror()));
  }
  return result;
}

std::unique_ptr<TextureCache> OiioImageLibrary::createTextureCache(float maxMegabytes) {
  return std::make_unique<OiioTextureCache>(maxMegabytes);
}

}  // namespace tessera::textures
