// Fuzz target: the EXR decoder the master runs on every uploaded tile (OpenEXR behind
// decodeExr, with the tile intake's limits). Bad input must end in ImageIoError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/image_io_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tessera::ExrImage image = tessera::decodeExr(bytes, tessera::kTileReadLimits);
    (void)image;
  } catch (const tessera::ImageIoError&) {
  }
  return 0;
}
