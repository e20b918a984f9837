#pragma once
// OpenEXR files on disk: a frame (or any image) written atomically, and read back whole.
#include <filesystem>

#include "renderer/image_io/exr_image.h"
#include "renderer/image_io/exr_write_options.h"

namespace tessera {

// Writes a scanline EXR whose data and display windows are the image at (0, 0). The file is
// written next to `path` under a temporary name and renamed into place when complete, so `path`
// never holds a partial file. Throws ImageIoError naming the path.
ExrWriteReport writeExrFile(const std::filesystem::path& path, const ImageBuffer& image,
                            const ExrWriteOptions& options = {});

// Reads every channel (scanline or tiled file, first part) as float.
ExrImage readExrFile(const std::filesystem::path& path, const ExrReadLimits& limits = {});

}  // namespace tessera
