#pragma once
// Display mapping to 8 bits, as the seed's "Output" section asks: linear radiometric values,
// optional exposure, a transfer function for the display (sRGB or a plain gamma), then
// quantisation to 256 levels with a dither pattern (ordered Bayer 8x8, or Floyd-Steinberg error
// diffusion) so smooth gradients do not band. Pure functions: no files.
//
// Both dithers work a row at a time, top to bottom: the ordered one depends only on a pixel's
// coordinates, and Floyd-Steinberg carries error only into the next row. So an image quantised
// in strips of any height (RowQuantizer) gives exactly the bytes of the whole image at once.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "renderer/util/image_buffer.h"

namespace tessera {

enum class TransferFunction { Srgb, Gamma };
enum class Dither { None, Ordered, FloydSteinberg };

struct DisplayMapping {
  TransferFunction transfer = TransferFunction::Srgb;
  float gamma = 2.2f;          // TransferFunction::Gamma: encoded = linear^(1 / gamma)
  float exposureStops = 0.0f;  // linear values are scaled by 2^exposureStops first
  Dither dither = Dither::FloydSteinberg;
};

// 8-bit interleaved pixels, 3 (RGB) or 4 (RGBA, straight alpha) channels.
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<uint8_t> pixels;
};

// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
float srgbEncode(float linear);

// Exposure, then the transfer function; the result is clamped to [0, 1]. NaN maps to 0.
float displayEncode(float linear, const DisplayMapping& mapping);

// Quantises values given in level units ([0, 255], interleaved, `channels` per pixel) to bytes.
// Floyd-Steinberg runs serpentine (alternate rows right to left) and per channel.
std::vector<uint8_t> quantizeLevels(std::span<const float> levels, int width, int height,
                                    int channels, Dither dither);

// Quantises level rows ([0, 255], `channels` values per pixel) top to bottom, keeping only the
// one row of error Floyd-Steinberg carries forward.
class RowQuantizer {
 public:
  RowQuantizer(int width, int channels, Dither dither);
  // Quantises the next row (`width` x `channels` levels) into `out` (as many bytes).
  void quantizeRow(std::span<const float> levels, std::span<uint8_t> out);
  int nextRow() const { return y_; }

 private:
  int width_, channels_;
  Dither dither_;
  int y_ = 0;
  // Floyd-Steinberg error carried into the current and the next row, with a guard pixel each side.
  std::vector<float> current_, next_;
};

// The preview bytes of an image's rows (display mapping, dither), one row at a time, top to
// bottom. The same bytes as quantize() gives for the whole image.
class PreviewRows {
 public:
  // Throws ImageIoError when `channels` have neither R, G, B nor Y.
  PreviewRows(int width, const std::vector<std::string>& channels, const DisplayMapping& mapping,
              bool withAlpha);
  int outputChannels() const { return withAlpha_ ? 4 : 3; }
  // `row`: `width` pixels of the channels given; `out`: width x outputChannels() bytes.
  void next(std::span<const float> row, std::span<uint8_t> out);

 private:
  int width_, inputChannels_;
  int r_ = -1, g_ = -1, b_ = -1, a_ = -1;
  DisplayMapping mapping_;
  bool withAlpha_;
  RowQuantizer quantizer_;
  std::vector<float> levels_;
};

// Maps an image's R, G, B (or a single Y, shown grey) to 8 bits. With `withAlpha`, A (1 if
// absent) is stored straight: colour is un-premultiplied first, as PNG expects. Throws
// ImageIoError when the image has neither R, G, B nor Y.
Image8 quantize(const ImageBuffer& image, const DisplayMapping& mapping, bool withAlpha = false);

}  // namespace tessera
