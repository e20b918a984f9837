#include "renderer/textures/image_textures.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "renderer/textures/image_library_module.h"
#include "renderer/textures/texture_error.h"

namespace tessera::textures {

struct ImageTextures::Entry {
  std::filesystem::path source;
  TextureEncoding encoding = TextureEncoding::kColor;
  int texture = -1;  // in the cache: the tiled mip-mapped file it reads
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

// Per-channel mean over the finite texels (a NaN texel does not poison the albedo).
Imath::C3f meanOfFiniteTexels(const DecodedImage& image) {
  double sum[4] = {0, 0, 0, 0};
  size_t count[4] = {0, 0, 0, 0};
  const size_t channels = static_cast<size_t>(image.channels);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const float v = image.pixels[i];
    if (!std::isfinite(v)) continue;
    sum[i % channels] += v;
    ++count[i % channels];
  }
  Imath::C3f mean(0.0f);
  for (int c = 0; c < 3; ++c) {
    const size_t k = static_cast<size_t>(std::min(c, image.channels < 3 ? 0 : c));
    mean[c] = count[k] ? static_cast<float>(sum[k] / static_cast<double>(count[k])) : 0.0f;
  }
  return mean;
}

}  // namespace

ImageTextures::ImageTextures(std::filesystem::path cacheDirectory, float maxCacheMegabytes)
    : cacheDirectory_(std::move(cacheDirectory)), maxCacheMegabytes_(maxCacheMegabytes) {
  if (cacheDirectory_.empty()) {
    cacheDirectory_ = freshCacheDirectory();
    ownsCacheDirectory_ = true;
  }
  std::filesystem::create_directories(cacheDirectory_);
}

ImageTextures::~ImageTextures() {
  cache_.reset();  // closes its files before the directory goes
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
  entry->width = image.image.width;
  entry->height = image.image.height;
  entry->channels = image.image.channels;
  entry->mean = meanOfFiniteTexels(image.image);

  try {
    // readLinearImage loaded the module, so this cannot fail on it.
    if (!cache_) cache_ = imageLibrary().createTextureCache(maxCacheMegabytes_);
    if (image.image.mipmapped && !image.wasDecodedFromSrgb) {
      entry->texture = cache_->openTexture(file.string(), owner);
    } else {
      const std::filesystem::path out =
          cacheDirectory_ / fmt::format("texture-{}.exr", entries_.size());
      entry->texture = cache_->makeTexture(image.image, file.string(), out.string(), owner);
    }
  } catch (const TextureError&) {
    throw;
  } catch (const std::exception& e) {
    throw TextureError(e.what());  // the module's message names the owner and the file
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
  if (!cache_->lookup(e.texture, st.x, st.y, fp, filter, channels, result)) {
    // Only a file that vanished or broke after loading gets here; shade it visibly wrong
    // (magenta) rather than crash a render that is hours in.
    for (int c = 0; c < channels; ++c) result[c] = (c == 1) ? 0.0f : 1.0f;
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
