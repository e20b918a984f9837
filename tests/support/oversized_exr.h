#pragma once
// A hostile tile for intake tests: a complete, valid OpenEXR image of `width` x `height` zeros in
// one channel, ZIP-compressed. Zeros compress about 1000:1, so a 4096 x 4096 image is some 50 kB
// of upload that a decoder trusting its header would expand to 64 MiB of float pixels.
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>

#include <string>
#include <vector>

#include "renderer/image_io/exr_memory_stream.h"

namespace tessera::testing {

inline std::string oversizedExr(int width, int height, const char* channel = "R") {
  const Imath::Box2i window(Imath::V2i(0, 0), Imath::V2i(width - 1, height - 1));
  Imf::Header header(window, window, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y,
                     Imf::ZIP_COMPRESSION);
  header.channels().insert(channel, Imf::Channel(Imf::HALF));
  MemoryOStream stream;
  {
    Imf::OutputFile file(stream, header);
    // One row of zeros serves every row (y stride 0), so writing holds one row, not the image.
    std::vector<Imath::half> row(static_cast<size_t>(width), Imath::half(0.0f));
    Imf::FrameBuffer frame;
    frame.insert(channel, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(row.data()),
                                     sizeof(Imath::half), 0));
    file.setFrameBuffer(frame);
    file.writePixels(height);
  }
  return stream.take();
}

}  // namespace tessera::testing
