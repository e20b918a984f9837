#include "renderer/image_io/quantize.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

// Bayer's 8x8 index matrix, built by the recursion M(2n) = [4M, 4M+2; 4M+3, 4M+1].
constexpr std::array<std::array<int, 8>, 8> makeBayer8() {
  std::array<std::array<int, 8>, 8> m{};
  for (int size = 1; size < 8; size *= 2)
    for (int y = size - 1; y >= 0; --y)
      for (int x = size - 1; x >= 0; --x) {
        const int v = 4 * m[y][x];
        m[y][x] = v;
        m[y][x + size] = v + 2;
        m[y + size][x] = v + 3;
        m[y + size][x + size] = v + 1;
      }
  return m;
}
constexpr auto kBayer8 = makeBayer8();

uint8_t toByte(float level) {
  return static_cast<uint8_t>(std::clamp(level, 0.0f, 255.0f));
}

void floydSteinberg(std::span<const float> levels, int width, int height, int channels,
                    std::vector<uint8_t>& out) {
  const size_t rowValues = static_cast<size_t>(width) * channels;
  // Error carried into the current and the next row, one guard pixel on each side.
  std::vector<float> current(rowValues + 2 * channels, 0.0f), next(current.size(), 0.0f);
  for (int y = 0; y < height; ++y) {
    const bool leftToRight = y % 2 == 0;
    const int step = leftToRight ? 1 : -1;
    for (int i = 0; i < width; ++i) {
      const int x = leftToRight ? i : width - 1 - i;
      for (int c = 0; c < channels; ++c) {
        const size_t at =
            static_cast<size_t>(y) * rowValues + static_cast<size_t>(x) * channels + c;
        const size_t e = static_cast<size_t>(x + 1) * channels + c;  // index with the guard
        const float wanted = levels[at] + current[e];
        const float chosen = std::clamp(std::round(wanted), 0.0f, 255.0f);
        out[at] = static_cast<uint8_t>(chosen);
        const float error = wanted - chosen;
        current[e + step * channels] += error * (7.0f / 16.0f);
        next[e - step * channels] += error * (3.0f / 16.0f);
        next[e] += error * (5.0f / 16.0f);
        next[e + step * channels] += error * (1.0f / 16.0f);
      }
    }
    std::swap(current, next);
    std::fill(next.begin(), next.end(), 0.0f);
  }
}

}  // namespace

float srgbEncode(float linear) {
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float displayEncode(float linear, const DisplayMapping& mapping) {
  if (std::isnan(linear)) return 0.0f;
  const float exposed = std::clamp(linear * std::exp2(mapping.exposureStops), 0.0f, 1.0f);
  const float encoded = mapping.transfer == TransferFunction::Srgb
                            ? srgbEncode(exposed)
                            : std::pow(exposed, 1.0f / mapping.gamma);
  return std::clamp(encoded, 0.0f, 1.0f);
}

std::vector<uint8_t> quantizeLevels(std::span<const float> levels, int width, int height,
                                    int channels, Dither dither) {
  std::vector<uint8_t> out(levels.size());
  switch (dither) {
    case Dither::None:
      for (size_t i = 0; i < levels.size(); ++i) out[i] = toByte(std::round(levels[i]));
      break;
    case Dither::Ordered:
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          // Thresholds (k + 0.5) / 64: a constant level n + f rounds up in ~64 f of 64 cells.
          const float threshold = (kBayer8[y % 8][x % 8] + 0.5f) / 64.0f;
          for (int c = 0; c < channels; ++c) {
            const size_t at = (static_cast<size_t>(y) * width + x) * channels + c;
            out[at] = toByte(std::floor(levels[at] + threshold));
          }
        }
      break;
    case Dither::FloydSteinberg:
      floydSteinberg(levels, width, height, channels, out);
      break;
  }
  return out;
}

Image8 quantize(const ImageBuffer& image, const DisplayMapping& mapping, bool withAlpha) {
  if (image.width < 0 || image.height < 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channelCount())
    throw ImageIoError(fmt::format("preview: {}x{} image with {} channels has {} values",
                                   image.width, image.height, image.channelCount(),
                                   image.pixels.size()));
  int r = image.channelIndex("R"), g = image.channelIndex("G"), b = image.channelIndex("B");
  if (r < 0 || g < 0 || b < 0) {
    const int y = image.channelIndex("Y");
    if (y < 0)
      throw ImageIoError(fmt::format("preview: image has channels {} but needs R, G, B or Y",
                                     fmt::join(image.channels, ",")));
    r = g = b = y;
  }
  const int a = image.channelIndex("A");
  const int channels = withAlpha ? 4 : 3;
  const size_t pixelCount = static_cast<size_t>(image.width) * image.height;
  std::vector<float> levels(pixelCount * channels);
  for (size_t p = 0; p < pixelCount; ++p) {
    const float* in = image.pixels.data() + p * image.channelCount();
    float* out = levels.data() + p * channels;
    float alpha = 1.0f;
    if (withAlpha) {
      alpha = a >= 0 && std::isfinite(in[a]) ? std::clamp(in[a], 0.0f, 1.0f) : 1.0f;
      // Alpha is linear coverage: rounded, never transfer-encoded or dithered away from 0/255.
      out[3] = std::round(alpha * 255.0f);
    }
    const float unpremultiply = withAlpha && alpha > 0.0f ? 1.0f / alpha : 1.0f;
    const int rgb[3] = {r, g, b};
    for (int c = 0; c < 3; ++c)
      out[c] = alpha > 0.0f ? 255.0f * displayEncode(in[rgb[c]] * unpremultiply, mapping) : 0.0f;
  }
  Image8 result{image.width, image.height, channels, {}};
  result.pixels = quantizeLevels(levels, image.width, image.height, channels, mapping.dither);
  if (withAlpha)  // the alpha levels are already whole numbers; keep them out of the dither
    for (size_t p = 0; p < pixelCount; ++p)
      result.pixels[p * 4 + 3] = static_cast<uint8_t>(levels[p * 4 + 3]);
  return result;
}

}  // namespace tessera
