#include "renderer/image_io/exr_header_check.h"

#include <OpenEXR/ImfChannelList.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <set>
#include <string>

#include "renderer/image_io/exr_layout.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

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

const char* pixelTypeName(Imf::PixelType type) {
  switch (type) {
    case Imf::HALF:
      return "half";
    case Imf::FLOAT:
      return "float";
    case Imf::UINT:
      return "uint";
    default:
      return "an unknown pixel type";
  }
}

std::string compressionName(Imf::Compression compression) {
  switch (compression) {
    case Imf::NO_COMPRESSION:
      return "none";
    case Imf::ZIP_COMPRESSION:
      return "zip";
    case Imf::ZIPS_COMPRESSION:
      return "zips";
    case Imf::PIZ_COMPRESSION:
      return "piz";
    case Imf::RLE_COMPRESSION:
      return "rle";
    case Imf::PXR24_COMPRESSION:
      return "pxr24";
    case Imf::B44_COMPRESSION:
      return "b44";
    case Imf::B44A_COMPRESSION:
      return "b44a";
    case Imf::DWAA_COMPRESSION:
      return "dwaa";
    case Imf::DWAB_COMPRESSION:
      return "dwab";
    default:
      return fmt::format("unknown ({})", static_cast<int>(compression));
  }
}

}  // namespace

void checkExrHeader(const Imf::Header& header, std::string_view source,
                    const ExrReadLimits& limits) {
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

void checkExrTileHeader(const Imf::Header& header, int version, std::string_view source,
                        const ExrTileExpectation& expected) {
  // The flags of the version field (OpenEXR's file layout): single-part tiled, non-image (deep)
  // and multi-part files are never what a tile writer makes.
  constexpr int kTiledFlag = 0x200, kDeepFlag = 0x800, kMultiPartFlag = 0x1000;
  if (version & (kDeepFlag | kMultiPartFlag))
    throw ImageIoError(fmt::format(
        "{}: version: flags {:#x} mark a deep or multi-part file, expected one scanline image",
        source, version & ~0xff));
  if ((version & kTiledFlag) || header.hasTileDescription())
    throw ImageIoError(
        fmt::format("{}: tiles: the image is stored in tiles, expected scanlines", source));
  const Imath::Box2i window = header.dataWindow();
  if (window != expected.dataWindow)
    throw ImageIoError(fmt::format(
        "{}: dataWindow: ({}, {}) - ({}, {}), expected ({}, {}) - ({}, {})", source, window.min.x,
        window.min.y, window.max.x, window.max.y, expected.dataWindow.min.x,
        expected.dataWindow.min.y, expected.dataWindow.max.x, expected.dataWindow.max.y));
  std::vector<std::string> names;  // as the file lists them (sorted)
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    names.emplace_back(it.name());
    const Imf::PixelType type = it.channel().type;
    const bool allowed = (type == Imf::HALF && expected.halfAllowed) ||
                         (type == Imf::FLOAT && expected.floatAllowed);
    if (!allowed)
      throw ImageIoError(fmt::format("{}: channels: '{}' stores {}, expected {}", source, it.name(),
                                     pixelTypeName(type),
                                     expected.halfAllowed && expected.floatAllowed ? "half or float"
                                     : expected.halfAllowed                        ? "half"
                                                                                   : "float"));
  }
  if (std::set<std::string>(names.begin(), names.end()) !=
      std::set<std::string>(expected.channels.begin(), expected.channels.end()))
    throw ImageIoError(fmt::format("{}: channels: [{}], expected [{}]", source,
                                   fmt::join(names, ", "), fmt::join(expected.channels, ", ")));
  if (header.compression() != toImfCompression(expected.compression))
    throw ImageIoError(fmt::format("{}: compression: {}, expected {}", source,
                                   compressionName(header.compression()),
                                   toString(expected.compression)));
}

Imf::Header readExrHeader(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                          int* versionOut) {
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
  in.seekg(0);
  if (versionOut) *versionOut = version;
  return header;
}

}  // namespace tessera
