#pragma once
// How Tessera's interleaved float buffers map onto OpenEXR headers and frame buffers. OpenEXR
// sorts channels by name; the buffer's own order travels in an attribute so a round trip keeps it.
#include <Imath/half.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>

#include <string>
#include <string_view>
#include <vector>

#include "renderer/image_io/exr_write_options.h"
#include "renderer/util/image_buffer.h"

namespace tessera {

inline constexpr const char* kExrChannelOrderAttribute = "tessera.channelOrder";

// Throws ImageIoError naming `target` when the buffer cannot be stored: empty, wrong pixel
// count, or channel names that are empty or repeated.
void validateForExr(const ImageBuffer& image, std::string_view target);

Imf::Compression toImfCompression(ExrCompression compression);

Imf::Header makeExrHeader(const Imath::Box2i& displayWindow, const Imath::Box2i& dataWindow,
                          const std::vector<std::string>& channels, ExrPixelType type,
                          ExrCompression compression);

// Slices over interleaved `pixels` (as in ImageBuffer) of `type` (FLOAT or HALF) covering
// `window`, addressed in absolute pixel coordinates (tiled files use the same).
Imf::FrameBuffer interleavedFrameBuffer(const std::vector<std::string>& channels,
                                        Imf::PixelType type, void* pixels,
                                        const Imath::Box2i& window);
inline Imf::FrameBuffer interleavedFrameBuffer(const std::vector<std::string>& channels,
                                               float* pixels, const Imath::Box2i& window) {
  return interleavedFrameBuffer(channels, Imf::FLOAT, pixels, window);
}

// OpenEXR converts only when reading: a half file is written from half values.
std::vector<Imath::half> toHalf(const std::vector<float>& values);

// The channels of `header` in the writer's order when it recorded one, otherwise R, G, B, A
// first and the rest as OpenEXR lists them.
std::vector<std::string> channelOrder(const Imf::Header& header);

}  // namespace tessera
