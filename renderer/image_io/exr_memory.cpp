#include "renderer/image_io/exr_memory.h"

#include "renderer/image_io/exr_memory_stream.h"
#include "renderer/image_io/exr_stream_io.h"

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

}  // namespace tessera
