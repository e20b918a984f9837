#include "renderer/image_io/exr_stream_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <fmt/format.h>

#include "renderer/image_io/exr_content_digest.h"
#include "renderer/image_io/exr_layout.h"
#include "renderer/image_io/half_range.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

void checkDigest(const Imf::Header& header, const ExrImage& exr, std::string_view source) {
  const auto* attribute = header.findTypedAttribute<Imf::StringAttribute>(kExrDigestAttribute);
  if (!attribute) return;
  const auto expected = digestFromHex(attribute->value());
  if (!expected)
    throw ImageIoError(
        fmt::format("{}: attribute {} is not a 16-digit hex digest", source, kExrDigestAttribute));
  if (*expected != exrContentDigest(exr))
    throw ImageIoError(
        fmt::format("{}: content does not match its digest (the data was damaged)", source));
}

// Everything a header must satisfy before OpenEXR or this file allocates for it.
void checkHeader(const Imf::Header& header, std::string_view source, const ExrReadLimits& limits) {
  const Imath::Box2i window = header.dataWindow();
  const long long width = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long height = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (width <= 0 || height <= 0)
    throw ImageIoError(fmt::format("{}: data window is empty", source));
  int channelCount = 0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& channel = it.channel();
    if (channel.xSampling != 1 || channel.ySampling != 1)
      throw ImageIoError(
          fmt::format("{}: channel '{}' is subsampled ({}x{}); only full-resolution "
                      "channels are supported",
                      source, it.name(), channel.xSampling, channel.ySampling));
    ++channelCount;
  }
  if (channelCount == 0) throw ImageIoError(fmt::format("{}: image has no channels", source));
  if (channelCount > limits.maxChannels)
    throw ImageIoError(fmt::format("{}: {} channels exceed the limit of {}", source, channelCount,
                                   limits.maxChannels));
  if (width > limits.maxSamples || height > limits.maxSamples ||
      width * height > limits.maxSamples / channelCount)
    throw ImageIoError(fmt::format("{}: {}x{} pixels x {} channels exceed the limit of {} samples",
                                   source, width, height, channelCount, limits.maxSamples));
}

// Reads a NUL-terminated name of at most 255 characters, as EXR headers store them.
std::string readName(Imf::IStream& in, std::string_view source) {
  std::string name;
  for (char c; name.size() <= 255;) {
    in.read(&c, 1);
    if (c == '\0') return name;
    name.push_back(c);
  }
  throw ImageIoError(fmt::format("{}: header has a name longer than 255 characters", source));
}

// OpenEXR allocates what an attribute's size field claims, and sizes its offset table from the
// data window, as soon as a file is opened. A damaged size or window is refused here first, from
// a walk over the header that knows how many bytes there are.
void precheckHeader(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                    const ExrReadLimits& limits) {
  unsigned char start[8];
  in.read(reinterpret_cast<char*>(start), sizeof start);
  const auto littleEndian = [](const unsigned char* at) {
    return static_cast<int>(at[0] | at[1] << 8 | at[2] << 16 | static_cast<unsigned>(at[3]) << 24);
  };
  if (littleEndian(start) != 20000630)
    throw ImageIoError(fmt::format("{}: not an OpenEXR image (wrong magic number)", source));
  for (std::string name = readName(in, source); !name.empty(); name = readName(in, source)) {
    readName(in, source);  // the attribute's type
    unsigned char sizeField[4];
    in.read(reinterpret_cast<char*>(sizeField), sizeof sizeField);
    const int size = littleEndian(sizeField);
    if (size < 0 || static_cast<uint64_t>(size) > totalBytes - in.tellg())
      throw ImageIoError(
          fmt::format("{}: header attribute '{}' claims {} bytes, more than the "
                      "data holds (damaged or truncated)",
                      source, name, size));
    in.seekg(in.tellg() + static_cast<uint64_t>(size));
  }
  in.seekg(sizeof start);
  int version = littleEndian(start + 4);
  Imf::Header header;
  header.readFrom(in, version);
  checkHeader(header, source, limits);
  in.seekg(0);
}

ExrImage readChecked(Imf::InputFile& file, std::string_view source, const ExrReadLimits& limits) {
  const Imf::Header& header = file.header();
  checkHeader(header, source, limits);
  if (!file.isComplete())
    throw ImageIoError(fmt::format("{}: image is incomplete (scanlines are missing)", source));

  const Imath::Box2i window = header.dataWindow();
  ExrImage exr;
  exr.origin = window.min;
  exr.displayWindow = header.displayWindow();
  exr.storedType = ExrPixelType::Half;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    if (it.channel().type != Imf::HALF) exr.storedType = ExrPixelType::Float;
  exr.image = ImageBuffer(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1,
                          channelOrder(header));
  file.setFrameBuffer(interleavedFrameBuffer(exr.image.channels, exr.image.pixels.data(), window));
  file.readPixels(window.min.y, window.max.y);
  checkDigest(header, exr, source);
  return exr;
}

}  // namespace

ExrWriteReport writeExrStream(Imf::OStream& out, const ImageBuffer& image, Imath::V2i origin,
                              const Imath::Box2i& displayWindow, const ExrWriteOptions& options,
                              std::string_view target, bool withDigest) {
  validateForExr(image, target);
  ExrImage exr{image, origin, displayWindow, options.pixelType};
  const ExrWriteReport report = fitValuesForExr(exr.image.pixels, options, target);
  exr.storedType = report.pixelType;
  try {
    Imf::Header header = makeExrHeader(displayWindow, exr.dataWindow(), exr.image.channels,
                                       report.pixelType, options.compression);
    if (withDigest)
      header.insert(kExrDigestAttribute, Imf::StringAttribute(digestToHex(exrContentDigest(exr))));
    Imf::OutputFile file(out, header);
    std::vector<Imath::half> halves;
    if (report.pixelType == ExrPixelType::Half) {
      halves = toHalf(exr.image.pixels);
      file.setFrameBuffer(
          interleavedFrameBuffer(exr.image.channels, Imf::HALF, halves.data(), exr.dataWindow()));
    } else {
      file.setFrameBuffer(
          interleavedFrameBuffer(exr.image.channels, exr.image.pixels.data(), exr.dataWindow()));
    }
    file.writePixels(exr.image.height);
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: cannot write EXR: {}", target, e.what()));
  }
  return report;
}

ExrImage readExrStream(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                       const ExrReadLimits& limits) {
  try {
    precheckHeader(in, totalBytes, source, limits);
    Imf::InputFile file(in);
    return readChecked(file, source, limits);
  } catch (const ImageIoError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: not a readable OpenEXR image: {}", source, e.what()));
  }
}

}  // namespace tessera
