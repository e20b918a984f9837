#pragma once
// PNG previews of rendered frames (libpng): 8-bit RGB or RGBA from quantize.h, tagged with the
// transfer function used (an sRGB chunk, or gAMA for a plain gamma) so viewers show it right.
// Encoded row by row (png_row_writer.h) straight to the file.
#include <filesystem>
#include <string>

#include "renderer/image_io/quantize.h"

namespace tessera {

// PNG file bytes for `image` (deterministic: no time stamp). Throws ImageIoError.
std::string encodePng(const Image8& image, const DisplayMapping& mapping);

// Quantises `image` and writes it to `path` atomically (temporary file, then rename).
void writePngPreview(const std::filesystem::path& path, const ImageBuffer& image,
                     const DisplayMapping& mapping = {}, bool withAlpha = false);

// What writePngPreviewFromExr held: the float strip it read into, and how many strips.
struct PngPreviewReport {
  size_t stripBytes = 0;  // capacity of the strip buffer: width x stripRows x channels floats
  int strips = 0;
};

// The preview of the EXR file `exr`, read `stripRows` rows at a time, so memory is a strip (and
// OpenEXR's buffer for one row of tiles), never the frame. The bytes are those writePngPreview
// gives for the whole image, whatever `stripRows` is. Throws ImageIoError naming the file.
PngPreviewReport writePngPreviewFromExr(const std::filesystem::path& path,
                                        const std::filesystem::path& exr,
                                        const DisplayMapping& mapping = {}, bool withAlpha = false,
                                        int stripRows = 64);

}  // namespace tessera
