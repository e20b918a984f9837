#include "renderer/textures/oiio/oiio_texture_cache.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <stdexcept>

namespace tessera::textures {

OiioTextureCache::OiioTextureCache(float maxMegabytes) {
  // A private system (shared = false): two scenes in one process never see each other's files.
  system_ = OIIO::TextureSystem::create(false);
  system_->attribute("max_memory_MB", maxMegabytes);
  // Every file it sees is already tiled and mip-mapped (ours or maketx's); automip only guards
  // against a user file that claims to be a texture but lacks levels.
  system_->attribute("automip", 1);
}

OiioTextureCache::~OiioTextureCache() {
  OIIO::TextureSystem::destroy(system_);
}

int OiioTextureCache::open(const std::string& textureFile, const std::string& source,
                           const std::string& owner) {
  OIIO::TextureSystem::TextureHandle* handle =
      system_->get_texture_handle(OIIO::ustring(textureFile));
  if (!handle || !system_->good(handle)) {
    throw std::runtime_error(fmt::format("{}: texture file '{}' cannot be opened for filtering: {}",
                                         owner, source, system_->geterror()));
  }
  handles_.push_back(handle);
  return static_cast<int>(handles_.size() - 1);
}

int OiioTextureCache::openTexture(const std::string& file, const std::string& owner) {
  return open(file, file, owner);
}

int OiioTextureCache::makeTexture(const DecodedImage& image, const std::string& source,
                                  const std::string& out, const std::string& owner) {
  const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  // make_texture only reads the pixels; ImageBuf wraps them without a copy.
  const OIIO::ImageBuf pixels(spec, const_cast<float*>(image.pixels.data()));
  OIIO::ImageSpec config;
  config.tile_width = 64;
  config.tile_height = 64;
  // Half keeps 8-bit sources exactly enough (its step near 1 is 2^-11 against 8-bit's 2^-8)
  // at half the disk and cache of float; 16-bit and float sources stay float.
  config.format =
      image.storedType == StoredPixelType::kUint8 ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT;
  config.attribute("compression", "zip");
  config.attribute("maketx:filtername", "box");
  if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, pixels, out, config)) {
    throw std::runtime_error(
        fmt::format("{}: texture file '{}' could not be mip-mapped into '{}': {}", owner, source,
                    out, OIIO::geterror()));
  }
  return open(out, source, owner);
}

bool OiioTextureCache::lookup(int texture, float s, float t, const TextureFootprint& fp,
                              TextureFilter filter, int channels, float* result) const {
  OIIO::TextureOpt options;
  options.swrap = OIIO::TextureOpt::WrapPeriodic;
  options.twrap = OIIO::TextureOpt::WrapPeriodic;
  switch (filter) {
    case TextureFilter::kAnisotropic:
      options.mipmode = OIIO::TextureOpt::MipModeAniso;
      break;
    case TextureFilter::kTrilinear:
      options.mipmode = OIIO::TextureOpt::MipModeTrilinear;
      break;
    case TextureFilter::kNearestLevel:
      options.mipmode = OIIO::TextureOpt::MipModeNoMIP;
      break;
  }
  options.interpmode = OIIO::TextureOpt::InterpBilinear;
  const bool ok = system_->texture(handles_[static_cast<size_t>(texture)], nullptr, options, s, t,
                                   fp.dsdx, fp.dtdx, fp.dsdy, fp.dtdy, channels, result);
  if (!ok) (void)system_->geterror();  // clear this thread's error
  return ok;
}

}  // namespace tessera::textures
