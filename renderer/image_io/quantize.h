#pragma once
// Display mapping to 8 bits, as the seed's "Output" section asks: linear radiometric values,
// optional exposure, a transfer function for the display (sRGB or a plain gamma), then
// quantisation to 256 levels with a dither pattern (ordered Bayer 8x8, or Floyd-Steinberg error
// diffusion) so smooth gradients do not band. Pure functions: no files.
#include <cstdint>
#include <span>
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

// Maps an image's R, G, B (or a single Y, shown grey) to 8 bits. With `withAlpha`, A (1 if
// absent) is stored straight: colour is un-premultiplied first, as PNG expects. Throws
// ImageIoError when the image has neither R, G, B nor Y.
Image8 quantize(const ImageBuffer& image, const DisplayMapping& mapping, bool withAlpha = false);

}  // namespace tessera
