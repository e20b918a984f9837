#pragma once
// What an EXR header must satisfy before OpenEXR allocates for it. OpenEXR allocates what an
// attribute's size field claims, and sizes its offset table from the data window, as soon as a
// file is opened; a damaged or hostile header is refused here first.
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>

#include <cstdint>
#include <string_view>

#include "renderer/image_io/exr_image.h"

namespace tessera {

// Throws ImageIoError naming `source` when the data window is empty, a channel is subsampled,
// or the image exceeds `limits`.
void checkExrHeader(const Imf::Header& header, std::string_view source,
                    const ExrReadLimits& limits);

// Throws ImageIoError naming `source` and the header field (version, tiles, dataWindow,
// channels, compression) that differs from `expected`. `version` is the file's version field.
void checkExrTileHeader(const Imf::Header& header, int version, std::string_view source,
                        const ExrTileExpectation& expected);

// Reads the header of the first part from a stream of `totalBytes` bytes, after a walk over its
// attributes that refuses sizes beyond the data, and rewinds the stream to its start. `version`
// receives the file's version and flags field. Nothing is checked beyond the attribute sizes:
// callers follow with checkExrHeader (and checkExrTileHeader). Throws ImageIoError naming
// `source`, or OpenEXR's exceptions for a truncated header.
Imf::Header readExrHeader(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                          int* version = nullptr);

}  // namespace tessera
