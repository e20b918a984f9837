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

RowQuantizer::RowQuantizer(int width, int channels, Dither dither)
    : width_(width), channels_(channels), dither_(dither) {
  if (dither == Dither::FloydSteinberg) {
    current_.assign((static_cast<size_t>(width) + 2) * channels, 0.0f);
    next_.assign(current_.size(), 0.0f);
  }
}

void RowQuantizer::quantizeRow(std::span<const float> levels, std::span<uint8_t> out) {
  const int y = y_++;
  switch (dither_) {
    case Dither::None:
      for (size_t i = 0; i < levels.size(); ++i) out[i] = toByte(std::round(levels[i]));
      return;
    case Dither::Ordered:
      for (int x = 0; x < width_; ++x) {
        // Thresholds (k + 0.5) / 64: a constant level n + f rounds up in ~64 f of 64 cells.
        const float threshold = (kBayer8[y % 8][x % 8] + 0.5f) / 64.0f;
        for (int c = 0; c < channels_; ++c) {
          const size_t at = static_cast<size_t>(x) * channels_ + c;
          out[at] = toByte(std::floor(levels[at] + threshold));
        }
      }
      return;
    case Dither::FloydSteinberg: {
      // Serpentine: even rows left to right, odd rows right to left.
      const bool leftToRight = y % 2 == 0;
      const int step = leftToRight ? 1 : -1;
      for (int i = 0; i < width_; ++i) {
        const int x = leftToRight ? i : width_ - 1 - i;
        for (int c = 0; c < channels_; ++c) {
          const size_t at = static_cast<size_t>(x) * channels_ + c;
          const size_t e = static_cast<size_t>(x + 1) * channels_ + c;  // index with the guard
          const float wanted = levels[at] + current_[e];
          const float chosen = std::clamp(std::round(wanted), 0.0f, 255.0f);
          out[at] = static_cast<uint8_t>(chosen);
          const float error = wanted - chosen;
          current_[e + step * channels_] += error * (7.0f / 16.0f);
          next_[e - step * channels_] += error * (3.0f / 16.0f);
          next_[e] += error * (5.0f / 16.0f);
          next_[e + step * channels_] += error * (1.0f / 16.0f);
        }
      }
      std::swap(current_, next_);
      std::fill(next_.begin(), next_.end(), 0.0f);
      return;
    }
  }
}

std::vector<uint8_t> quantizeLevels(std::span<const float> levels, int width, int height,
                                    int channels, Dither dither) {
  std::vector<uint8_t> out(levels.size());
  RowQuantizer rows(width, channels, dither);
  const size_t rowValues = static_cast<size_t>(width) * channels;
  for (int y = 0; y < height; ++y)
    rows.quantizeRow(levels.subspan(y * rowValues, rowValues),
                     std::span(out).subspan(y * rowValues, rowValues));
  return out;
}

PreviewRows::PreviewRows(int width, const std::vector<std::string>& channels,
                         const DisplayMapping& mapping, bool withAlpha)
    : width_(width),
      inputChannels_(static_cast<int>(channels.size())),
      mapping_(mapping),
      withAlpha_(withAlpha),
      quantizer_(width, withAlpha ? 4 : 3, mapping.dither),
      levels_(static_cast<size_t>(width) * (withAlpha ? 4 : 3)) {
  const auto indexOf = [&](const char* name) {
    for (size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return static_cast<int>(i);
    return -1;
  };
  r_ = indexOf("R"), g_ = indexOf("G"), b_ = indexOf("B"), a_ = indexOf("A");
  if (r_ < 0 || g_ < 0 || b_ < 0) {
    const int y = indexOf("Y");
    if (y < 0)
      throw ImageIoError(fmt::format("preview: image has channels {} but needs R, G, B or Y",
                                     fmt::join(channels, ",")));
    r_ = g_ = b_ = y;
  }
}

void PreviewRows::next(std::span<const float> row, std::span<uint8_t> out) {
  const int channels = outputChannels();
  const int rgb[3] = {r_, g_, b_};
  for (int x = 0; x < width_; ++x) {
    const float* in = row.data() + static_cast<size_t>(x) * inputChannels_;
    float* level = levels_.data() + static_cast<size_t>(x) * channels;
    float alpha = 1.0f;
    if (withAlpha_) {
      alpha = a_ >= 0 && std::isfinite(in[a_]) ? std::clamp(in[a_], 0.0f, 1.0f) : 1.0f;
      // Alpha is linear coverage: rounded, never transfer-encoded or dithered away from 0/255.
      level[3] = std::round(alpha * 255.0f);
    }
    const float unpremultiply = withAlpha_ && alpha > 0.0f ? 1.0f / alpha : 1.0f;
    for (int c = 0; c < 3; ++c)
      level[c] = alpha > 0.0f ? 255.0f * displayEncode(in[rgb[c]] * unpremultiply, mapping_) : 0.0f;
  }
  quantizer_.quantizeRow(levels_, out);
  if (withAlpha_)  // the alpha levels are already whole numbers; keep them out of the dither
    for (int x = 0; x < width_; ++x) out[x * 4 + 3] = static_cast<uint8_t>(levels_[x * 4 + 3]);
}

Image8 quantize(const ImageBuffer& image, const DisplayMapping& mapping, bool withAlpha) {
  if (image.width < 0 || image.height < 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channelCount())
    throw ImageIoError(fmt::format("preview: {}x{} image with {} channels has {} values",
                                   image.width, image.height, image.channelCount(),
                                   image.pixels.size()));
  PreviewRows rows(image.width, image.channels, mapping, withAlpha);
  Image8 result{image.width, image.height, rows.outputChannels(), {}};
  result.pixels.resize(static_cast<size_t>(image.width) * image.height * result.channels);
  const size_t inRow = static_cast<size_t>(image.width) * image.channelCount();
  const size_t outRow = static_cast<size_t>(image.width) * result.channels;
  for (int y = 0; y < image.height; ++y)
    rows.next(std::span(image.pixels).subspan(y * inRow, inRow),
              std::span(result.pixels).subspan(y * outRow, outRow));
  return result;
}

}  // namespace tessera
