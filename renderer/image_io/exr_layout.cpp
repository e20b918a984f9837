#include "renderer/image_io/exr_layout.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfStringVectorAttribute.h>
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "renderer/image_io/image_io_error.h"

namespace tessera {

Imf::Compression toImfCompression(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::Zip:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz:
      return Imf::PIZ_COMPRESSION;
    case ExrCompression::None:
      return Imf::NO_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

void validateForExr(const ImageBuffer& image, std::string_view target) {
  if (image.width <= 0 || image.height <= 0)
    throw ImageIoError(
        fmt::format("{}: image size {}x{} must be positive", target, image.width, image.height));
  if (image.channels.empty()) throw ImageIoError(fmt::format("{}: image has no channels", target));
  const size_t expected = static_cast<size_t>(image.width) * image.height * image.channels.size();
  if (image.pixels.size() != expected)
    throw ImageIoError(fmt::format("{}: {}x{} image with {} channels needs {} values, has {}",
                                   target, image.width, image.height, image.channels.size(),
                                   expected, image.pixels.size()));
  std::set<std::string> seen;
  for (const std::string& name : image.channels) {
    if (name.empty()) throw ImageIoError(fmt::format("{}: a channel name is empty", target));
    if (!seen.insert(name).second)
      throw ImageIoError(fmt::format("{}: channel '{}' appears twice", target, name));
  }
}

Imf::Header makeExrHeader(const Imath::Box2i& displayWindow, const Imath::Box2i& dataWindow,
                          const std::vector<std::string>& channels, ExrPixelType type,
                          ExrCompression compression) {
  Imf::Header header(displayWindow, dataWindow, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y,
                     toImfCompression(compression));
  const Imf::PixelType imfType = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
  for (const std::string& name : channels) header.channels().insert(name, Imf::Channel(imfType));
  header.insert(kExrChannelOrderAttribute, Imf::StringVectorAttribute(channels));
  return header;
}

Imf::FrameBuffer interleavedFrameBuffer(const std::vector<std::string>& channels,
                                        Imf::PixelType type, void* pixels,
                                        const Imath::Box2i& window) {
  const size_t elementSize = type == Imf::HALF ? sizeof(Imath::half) : sizeof(float);
  const size_t xStride = elementSize * channels.size();
  const size_t yStride = xStride * static_cast<size_t>(window.max.x - window.min.x + 1);
  Imf::FrameBuffer frameBuffer;
  for (size_t c = 0; c < channels.size(); ++c)
    frameBuffer.insert(channels[c],
                       Imf::Slice::Make(type, static_cast<char*>(pixels) + c * elementSize, window,
                                        xStride, yStride));
  return frameBuffer;
}

std::vector<Imath::half> toHalf(const std::vector<float>& values) {
  return std::vector<Imath::half>(values.begin(), values.end());
}

std::vector<std::string> channelOrder(const Imf::Header& header) {
  std::vector<std::string> inFile;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    inFile.emplace_back(it.name());

  if (const auto* recorded =
          header.findTypedAttribute<Imf::StringVectorAttribute>(kExrChannelOrderAttribute)) {
    std::vector<std::string> order = recorded->value();
    std::vector<std::string> a = order, b = inFile;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a == b) return order;  // another tool may have dropped channels: then it is stale
  }
  std::vector<std::string> order;
  for (const char* first : {"R", "G", "B", "A"})
    if (std::find(inFile.begin(), inFile.end(), first) != inFile.end()) order.emplace_back(first);
  for (const std::string& name : inFile)
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  return order;
}

}  // namespace tessera
