#pragma once
// A filtering texture cache over tiled, mip-mapped files (the image module implements it with
// OpenImageIO's TextureSystem). Errors are std::runtime_error whose message names `owner` and
// the source file; the caller turns them into TextureError.
#include <string>

#include "renderer/textures/decoded_image.h"
#include "renderer/textures/texture_filter.h"
#include "renderer/textures/texture_footprint.h"

namespace tessera::textures {

class TextureCache {
 public:
  virtual ~TextureCache() = default;

  // Opens `file`, which already is a tiled mip-map, as it is. Returns the texture's index.
  virtual int openTexture(const std::string& file, const std::string& owner) = 0;
  // Writes `image` (linear float) as a tiled mip-mapped file `out`, 64 x 64 tiles, zip, box
  // filter; half where the source was 8-bit, float otherwise; then opens it. `source` is the
  // user's file, for messages.
  virtual int makeTexture(const DecodedImage& image, const std::string& source,
                          const std::string& out, const std::string& owner) = 0;
  // Filtered lookup of the first `channels` channels at (s, t), periodic in both, bilinear
  // within a level. Thread-safe. False when the file broke after it was opened.
  virtual bool lookup(int texture, float s, float t, const TextureFootprint& footprint,
                      TextureFilter filter, int channels, float* result) const = 0;
};

}  // namespace tessera::textures
