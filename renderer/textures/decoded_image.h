#pragma once
// An image file's pixels as float, exactly as stored (no colour decoding), with what the file
// said about them: its pixel type, whether it is display-encoded and whether it already is a
// tiled mip-map. Plain data, so it can cross the image module's boundary.
#include <vector>

namespace tessera::textures {

// The file's own pixel type.
enum class StoredPixelType { kUint8, kUint16, kHalf, kFloat, kOther };

struct DecodedImage {
  int width = 0, height = 0;
  int channels = 0;           // the file's first channels, at most 4
  std::vector<float> pixels;  // row-major from the top row, channels interleaved
  StoredPixelType storedType = StoredPixelType::kOther;
  // Tagged sRGB / gamma 2.2, or 8/16-bit integer without a colour-space tag (PNG, JPEG, TGA).
  bool displayEncoded = false;
  bool mipmapped = false;  // tiled with several MIP levels (e.g. made by maketx)
};

}  // namespace tessera::textures
