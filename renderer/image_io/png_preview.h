#pragma once
// PNG previews of rendered frames (libpng): 8-bit RGB or RGBA from quantize.h, tagged with the
// transfer function used (an sRGB chunk, or gAMA for a plain gamma) so viewers show it right.
#include <filesystem>
#include <string>

#include "renderer/image_io/quantize.h"

namespace tessera {

// PNG file bytes for `image` (deterministic: no time stamp). Throws ImageIoError.
std::string encodePng(const Image8& image, const DisplayMapping& mapping);

// Quantises `image` and writes it to `path` atomically (temporary file, then rename).
void writePngPreview(const std::filesystem::path& path, const ImageBuffer& image,
                     const DisplayMapping& mapping = {}, bool withAlpha = false);

}  // namespace tessera
