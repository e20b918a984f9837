// Fuzz target: the tile intake's decoder, what the master runs on every uploaded tile
// (decodeExrTile: the header checked against the task's rectangle, channels and compression,
// then OpenEXR). The expectation is the seeds' shape (24 x 16 at (0, 0), R, G, B, A), under each
// tile compression a job may ask for. Bad input must end in ImageIoError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/image_io_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  tessera::ExrTileExpectation expected;
  expected.dataWindow = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(23, 15));
  expected.channels = {"R", "G", "B", "A"};
  for (const auto compression : {tessera::ExrCompression::Zip, tessera::ExrCompression::Piz,
                                 tessera::ExrCompression::None}) {
    expected.compression = compression;
    try {
      const tessera::ExrImage image = tessera::decodeExrTile(bytes, expected);
      (void)image;
    } catch (const tessera::ImageIoError&) {
    }
  }
  return 0;
}
