#pragma once
// Image textures for a scene, through the image module's texture cache (OpenImageIO's
// TextureSystem, loaded on the first load(): see image_library_module.h): mip-mapped, tile-cached,
// filtered over the footprint ellipse (anisotropic / EWA-like, or trilinear). The renderer
// holds one ImageTextures per prepared scene, loads every texture while preparing it, and then
// looks them up from any number of threads.
//
// Each file is read once, decoded to linear (sRGB colour maps; data maps as stored) and turned
// into a tiled, mip-mapped float texture in a private cache directory, so mip averages are
// averages of linear reflectance. Files that already are tiled mip-maps (maketx output) are used
// directly. Coordinates follow OpenImageIO: (s, t) = (0, 0) is the top-left of the image, s to
// the right, t down; both wrap periodically. OBJ's vt has v up, so OBJ meshes look up
// t = 1 - v (see objTextureCoordinates).
#include <Imath/ImathColor.h>
#include <Imath/ImathVec.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "renderer/textures/linear_image_reader.h"
#include "renderer/textures/texture_cache.h"
#include "renderer/textures/texture_filter.h"
#include "renderer/textures/texture_footprint.h"

namespace tessera::textures {

// An opened texture; cheap to copy. Invalid (-1) until returned by ImageTextures::load.
struct TextureId {
  int index = -1;
  bool valid() const { return index >= 0; }
};

// OBJ vt (v up) to OpenImageIO's (s, t) (t down).
inline Imath::V2f objTextureCoordinates(const Imath::V2f& vt) {
  return {vt.x, 1.0f - vt.y};
}

class ImageTextures {
 public:
  // `cacheDirectory` empty: a fresh directory under the system temp dir, removed on
  // destruction. maxCacheMegabytes bounds the tile cache.
  explicit ImageTextures(std::filesystem::path cacheDirectory = {}, float maxCacheMegabytes = 512);
  ~ImageTextures();
  ImageTextures(const ImageTextures&) = delete;
  ImageTextures& operator=(const ImageTextures&) = delete;

  // Opens `file` for `materialName`'s `slot` (e.g. "map_Kd"). Loading the same file with the
  // same encoding twice returns the same id. Throws TextureError naming the file, the material
  // and the slot when the file is missing, unreadable or not an image. Not concurrent with
  // lookups: load everything first.
  TextureId load(const std::filesystem::path& file, const std::string& materialName,
                 const std::string& slot, TextureEncoding encoding = TextureEncoding::kColor);

  // Filtered RGB at (s, t) over the footprint. Grey textures replicate. Thread-safe.
  Imath::C3f lookupColor(TextureId id, const Imath::V2f& st, const TextureFootprint& footprint,
                         TextureFilter filter = TextureFilter::kAnisotropic) const;
  // Filtered first channel (heights, exponents). Thread-safe.
  float lookupScalar(TextureId id, const Imath::V2f& st, const TextureFootprint& footprint,
                     TextureFilter filter = TextureFilter::kAnisotropic) const;

  // Mean of the linear texels (RGB), for radiosity patches that take a texture's average
  // albedo while the final shading multiplies by the texture itself.
  Imath::C3f meanColor(TextureId id) const;
  int width(TextureId id) const;
  int height(TextureId id) const;
  int channelCount(TextureId id) const;
  const std::filesystem::path& sourceFile(TextureId id) const;

 private:
  struct Entry;
  const Entry& entry(TextureId id) const;
  void lookup(TextureId id, const Imath::V2f& st, const TextureFootprint& footprint,
              TextureFilter filter, int channels, float* result) const;

  std::filesystem::path cacheDirectory_;
  bool ownsCacheDirectory_ = false;
  float maxCacheMegabytes_;
  std::unique_ptr<TextureCache> cache_;  // made by the first load()
  std::vector<std::unique_ptr<Entry>> entries_;
  std::mutex loadMutex_;
};

}  // namespace tessera::textures
