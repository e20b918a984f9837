#include "renderer/image_io/exr_memory.h"

#include <fmt/format.h>

#include "renderer/image_io/exr_header_check.h"
#include "renderer/image_io/exr_memory_stream.h"
#include "renderer/image_io/exr_stream_io.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {

EncodedExr encodeExr(const ImageBuffer& image, Imath::V2i origin, const ExrWriteOptions& options,
                     std::optional<Imath::Box2i> displayWindow) {
  const Imath::Box2i dataWindow(origin, origin + Imath::V2i(image.width - 1, image.height - 1));
  MemoryOStream stream;
  EncodedExr encoded;
  encoded.report = writeExrStream(stream, image, origin, displayWindow.value_or(dataWindow),
                                  options, "EXR bytes", true);
  encoded.bytes = stream.take();
  return encoded;
}

ExrImage decodeExr(std::string_view bytes, const ExrReadLimits& limits) {
  MemoryIStream stream(bytes);
  return readExrStream(stream, bytes.size(), "EXR bytes", limits);
}

ExrImage decodeExrTile(std::string_view bytes, const ExrTileExpectation& expected) {
  constexpr std::string_view kSource = "EXR tile";
  const Imath::Box2i& window = expected.dataWindow;
  const long long pixels = (static_cast<long long>(window.max.x) - window.min.x + 1) *
                           (static_cast<long long>(window.max.y) - window.min.y + 1);
  const int channels = static_cast<int>(expected.channels.size());
  if (pixels <= 0 || channels == 0)
    throw ImageIoError(
        fmt::format("{}: nothing is expected (empty rectangle or no channels)", kSource));
  MemoryIStream stream(bytes);
  try {
    int version = 0;
    const Imf::Header header = readExrHeader(stream, bytes.size(), kSource, &version);
    checkExrTileHeader(header, version, kSource, expected);
  } catch (const ImageIoError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: not a readable OpenEXR image: {}", kSource, e.what()));
  }
  return readExrStream(stream, bytes.size(), kSource, {pixels * channels, channels});
}

}  // namespace tessera
