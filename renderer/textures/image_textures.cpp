#include "renderer/textures/image_textures.h"

#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <system_error>

#include "renderer/textures/texture_error.h"

namespace tessera::textures {

struct ImageTextures::Entry {
  std::filesystem::path source;
  TextureEncoding encoding = TextureEncoding::kColor;
  OIIO::ustring textureFile;  // the tiled mip-mapped file the TextureSystem reads
  OIIO::TextureSystem::TextureHandle* handle = nullptr;
  int width = 0, height = 0, channels = 0;
  Imath::C3f mean{0.0f, 0.0f, 0.0f};
};

namespace {

std::filesystem::path freshCacheDirectory() {
  static std::atomic<int> counter{0};
  return std::filesystem::temp_directory_path() /
         fmt::format("tessera-textures-{}-{}", static_cast<long>(getpid()), counter++);
}

std::string ownerName(const std::string& material, const std::string& slot) {
  return fmt::format("material '{}' {}", material, slot);
}

}  // namespace

ImageTextures::ImageTextures(std::filesystem::path cacheDirectory, float maxCacheMegabytes)
    : cacheDirectory_(std::move(cacheDirectory)) {
  if (cacheDirectory_.empty()) {
    cacheDirectory_ = freshCacheDirectory();
    ownsCacheDirectory_ = true;
  }
  std::filesystem::create_directories(cacheDirectory_);
  // A private system (shared = false): two scenes in one process never see each other's files.
  system_ = OIIO::TextureSystem::create(false);
  system_->attribute("max_memory_MB", maxCacheMegabytes);
  // Every file it sees is already tiled and mip-mapped (ours or maketx's); automip only guards
  // against a user file that claims to be a texture but lacks levels.
  system_->attribute("automip", 1);
}

ImageTextures::~ImageTextures() {
  if (system_) OIIO::TextureSystem::destroy(system_);
  if (ownsCacheDirectory_) {
    std::error_code ec;
    std::filesystem::remove_all(cacheDirectory_, ec);
  }
}

TextureId ImageTextures::load(const std::filesystem::path& file, const std::string& materialName,
                              const std::string& slot, TextureEncoding encoding) {
  std::lock_guard lock(loadMutex_);
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i]->source == file && entries_[i]->encoding == encoding)
      return TextureId{static_cast<int>(i)};

  const std::string owner = ownerName(materialName, slot);
  LinearImage image = readLinearImage(file, owner, encoding);
  auto entry = std::make_unique<Entry>();
  entry->source = file;
  entry->encoding = encoding;
  const OIIO::ImageSpec& spec = image.pixels.spec();
  entry->width = spec.width;
  entry->height = spec.height;
  entry->channels = spec.nchannels;

  const auto stats = OIIO::ImageBufAlgo::computePixelStats(image.pixels);
  for (int c = 0; c < 3; ++c)
    entry->mean[c] = static_cast<float>(stats.avg[std::min(c, entry->channels < 3 ? 0 : c)]);

  if (image.fileIsMipmapped && !image.wasDecodedFromSrgb) {
    entry->textureFile = OIIO::ustring(file.string());
  } else {
    const std::filesystem::path out =
        cacheDirectory_ / fmt::format("texture-{}.exr", entries_.size());
    OIIO::ImageSpec config;
    config.tile_width = 64;
    config.tile_height = 64;
    // Half keeps 8-bit sources exactly enough (its step near 1 is 2^-11 against 8-bit's 2^-8)
    // at half the disk and cache of float; 16-bit and float sources stay float.
    config.format = image.storedFormat.basetype == OIIO::TypeDesc::UINT8 ? OIIO::TypeDesc::HALF
                                                                         : OIIO::TypeDesc::FLOAT;
    config.attribute("compression", "zip");
    config.attribute("maketx:filtername", "box");
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, image.pixels,
                                          out.string(), config)) {
      throw TextureError(fmt::format("{}: texture file '{}' could not be mip-mapped into '{}': {}",
                                     owner, file.string(), out.string(), OIIO::geterror()));
    }
    entry->textureFile = OIIO::ustring(out.string());
  }
  entry->handle = system_->get_texture_handle(entry->textureFile);
  if (!entry->handle || !system_->good(entry->handle)) {
    throw TextureError(fmt::format("{}: texture file '{}' cannot be opened for filtering: {}",
                                   owner, file.string(), system_->geterror()));
  }
  entries_.push_back(std::move(entry));
  return TextureId{static_cast<int>(entries_.size() - 1)};
}

const ImageTextures::Entry& ImageTextures::entry(TextureId id) const {
  if (id.index < 0 || static_cast<size_t>(id.index) >= entries_.size())
    throw TextureError(fmt::format("image textures: texture id {} was never loaded", id.index));
  return *entries_[static_cast<size_t>(id.index)];
}

void ImageTextures::lookup(TextureId id, const Imath::V2f& st, const TextureFootprint& fp,
                           TextureFilter filter, int channels, float* result) const {
  const Entry& e = entry(id);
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
  const bool ok = system_->texture(e.handle, nullptr, options, st.x, st.y, fp.dsdx, fp.dtdx,
                                   fp.dsdy, fp.dtdy, channels, result);
  if (!ok) {
    // Only a file that vanished or broke after loading gets here; shade it visibly wrong
    // (magenta) rather than crash a render that is hours in.
    for (int c = 0; c < channels; ++c) result[c] = (c == 1) ? 0.0f : 1.0f;
    (void)system_->geterror();
  }
}

Imath::C3f ImageTextures::lookupColor(TextureId id, const Imath::V2f& st,
                                      const TextureFootprint& footprint,
                                      TextureFilter filter) const {
  float rgb[3] = {0.0f, 0.0f, 0.0f};
  const int channels = entry(id).channels;
  if (channels >= 3) {
    lookup(id, st, footprint, filter, 3, rgb);
    return {rgb[0], rgb[1], rgb[2]};
  }
  lookup(id, st, footprint, filter, 1, rgb);
  return {rgb[0], rgb[0], rgb[0]};
}

float ImageTextures::lookupScalar(TextureId id, const Imath::V2f& st,
                                  const TextureFootprint& footprint, TextureFilter filter) const {
  float value = 0.0f;
  lookup(id, st, footprint, filter, 1, &value);
  return value;
}

Imath::C3f ImageTextures::meanColor(TextureId id) const {
  return entry(id).mean;
}
int ImageTextures::width(TextureId id) const {
  return entry(id).width;
}
int ImageTextures::height(TextureId id) const {
  return entry(id).height;
}
int ImageTextures::channelCount(TextureId id) const {
  return entry(id).channels;
}
const std::filesystem::path& ImageTextures::sourceFile(TextureId id) const {
  return entry(id).source;
}

}  // namespace tessera::textures
