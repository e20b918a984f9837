#pragma once
// EXR images as bytes in memory: how farm workers ship tiles. The tile's pixel origin in the
// frame is kept in the EXR data window, and a content digest lets the decoder guarantee that a
// tile either decodes to exactly what was encoded or throws (truncated, corrupt, bit-flipped).
#include <optional>
#include <string>
#include <string_view>

#include "renderer/image_io/exr_image.h"
#include "renderer/image_io/exr_write_options.h"

namespace tessera {

struct EncodedExr {
  std::string bytes;  // a complete OpenEXR file image (std::string: a protobuf bytes field)
  ExrWriteReport report;
};

// A tile of a frame is small: this bounds what a damaged header could make the decoder allocate.
inline constexpr ExrReadLimits kTileReadLimits{1LL << 24, 256};

// `displayWindow` is the whole frame when known; by default the tile's own rectangle.
EncodedExr encodeExr(const ImageBuffer& image, Imath::V2i origin,
                     const ExrWriteOptions& options = {},
                     std::optional<Imath::Box2i> displayWindow = std::nullopt);

// Throws ImageIoError ("EXR bytes: ...") when the bytes are not a complete, readable EXR within
// `limits`. Images from encodeExr carry a digest, so for them any damage at all throws; bytes
// from other writers get OpenEXR's structural checks only.
ExrImage decodeExr(std::string_view bytes, const ExrReadLimits& limits = kTileReadLimits);

// decodeExr for a tile whose shape the receiver knows: the header must match `expected`
// (checkExrTileHeader) before anything is decoded, and the pixels may not exceed its rectangle.
// Throws ImageIoError ("EXR tile: <field>: ...").
ExrImage decodeExrTile(std::string_view bytes, const ExrTileExpectation& expected);

}  // namespace tessera
