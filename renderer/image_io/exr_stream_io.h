#pragma once
// Writing and reading one scanline EXR image over any OpenEXR stream: the common core of the
// file (exr_file.h) and in-memory (exr_memory.h) forms.
#include <OpenEXR/ImfIO.h>

#include <cstdint>
#include <string_view>

#include "renderer/image_io/exr_image.h"
#include "renderer/image_io/exr_write_options.h"

namespace tessera {

// Stores `image` as the data window starting at `origin`. Non-finite values and half overflow
// follow half_range.h. With `withDigest`, the header carries exrContentDigest() so that a reader
// verifies every value. Errors are ImageIoError naming `target`.
ExrWriteReport writeExrStream(Imf::OStream& out, const ImageBuffer& image, Imath::V2i origin,
                              const Imath::Box2i& displayWindow, const ExrWriteOptions& options,
                              std::string_view target, bool withDigest);

// Reads every channel as float from a stream of `totalBytes` bytes. Throws ImageIoError naming
// `source` when the data is not a readable EXR, is incomplete, exceeds `limits`, has subsampled
// channels, or fails its digest.
ExrImage readExrStream(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                       const ExrReadLimits& limits);

}  // namespace tessera
