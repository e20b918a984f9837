#pragma once
// A 64-bit digest of what an EXR holds (windows, channel names and types, stored values).
// Encoded tiles carry it, so a decoder can tell a tile that decodes exactly from one that was
// damaged in transit in a way OpenEXR itself cannot notice (e.g. a flipped bit in raw pixels).
#include <cstdint>
#include <optional>
#include <string>

#include "renderer/image_io/exr_image.h"

namespace tessera {

inline constexpr const char* kExrDigestAttribute = "tessera.contentDigest";

uint64_t exrContentDigest(const ExrImage& exr);

std::string digestToHex(uint64_t digest);
std::optional<uint64_t> digestFromHex(const std::string& text);

}  // namespace tessera
