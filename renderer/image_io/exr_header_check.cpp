#include "renderer/image_io/exr_header_check.h"

#include <OpenEXR/ImfChannelList.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <limits>
#include <map>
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

// How many bytes OpenEXR itself reads for a value of `type` whose size field says `size`, or -1
// for types it reads by the size field (string, opaque types, ...). The stream is at the value;
// reads stay within `size` plus what a damaged value makes them run over (the caller refuses
// that).
template <typename LittleEndian>
int64_t valueBytes(Imf::IStream& in, const std::string& type, int size,
                   const LittleEndian& littleEndian) {
  static const std::map<std::string, int> kFixed = {{"box2i", 16},      {"box2f", 16},
                                                    {"compression", 1}, {"lineOrder", 1},
                                                    {"envmap", 1},      {"deepImageState", 1},
                                                    {"float", 4},       {"int", 4},
                                                    {"double", 8},      {"v2i", 8},
                                                    {"v2f", 8},         {"v2d", 16},
                                                    {"v3i", 12},        {"v3f", 12},
                                                    {"v3d", 24},        {"m33f", 36},
                                                    {"m33d", 72},       {"m44f", 64},
                                                    {"m44d", 128},      {"chromaticities", 32},
                                                    {"keycode", 28},    {"timecode", 8},
                                                    {"rational", 8},    {"tiledesc", 9}};
  if (auto fixed = kFixed.find(type); fixed != kFixed.end()) return fixed->second;
  unsigned char field[4];
  if (type == "chlist") {  // entries up to an empty name: name, type, pLinear + 3, x and y sampling
    int64_t taken = 0;
    for (std::string channel = readName(in, "chlist"); !channel.empty();
         channel = readName(in, "chlist")) {
      taken += static_cast<int64_t>(channel.size()) + 1 + 16;
      if (taken > size) return taken;
      char rest[16];
      in.read(rest, sizeof rest);
    }
    return taken + 1;
  }
  if (type == "stringvector") {  // (length, bytes) pairs filling the size
    int64_t taken = 0;
    while (taken < size) {
      if (size - taken < 4) return size + 1;
      in.read(reinterpret_cast<char*>(field), sizeof field);
      const int length = littleEndian(field);
      if (length < 0 || length > size - taken - 4) return size + 1;
      taken += 4 + length;
      in.seekg(in.tellg() + static_cast<uint64_t>(length));
    }
    return taken;
  }
  if (type == "preview") {  // width, height, then width x height RGBA bytes
    if (size < 8) return 8;
    unsigned char dimensions[8];
    in.read(reinterpret_cast<char*>(dimensions), sizeof dimensions);
    const auto width = static_cast<uint32_t>(littleEndian(dimensions));
    const auto height = static_cast<uint32_t>(littleEndian(dimensions + 4));
    // Two 32-bit sizes can claim up to 2^66 bytes: saturate instead of overflowing.
    const uint64_t pixels = static_cast<uint64_t>(width) * height;
    constexpr int64_t kMost = std::numeric_limits<int64_t>::max();
    return pixels > (kMost - 8) / 4 ? kMost : 8 + 4 * static_cast<int64_t>(pixels);
  }
  return -1;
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
    const std::string type = readName(in, source);
    unsigned char sizeField[4];
    in.read(reinterpret_cast<char*>(sizeField), sizeof sizeField);
    const int size = littleEndian(sizeField);
    if (size < 0 || static_cast<uint64_t>(size) > totalBytes - in.tellg())
      throw ImageIoError(
          fmt::format("{}: header attribute '{}' claims {} bytes, more than the "
                      "data holds (damaged or truncated)",
                      source, name, size));
    const uint64_t valueStart = in.tellg();
    // OpenEXR reads some types by their content, not by the size field; where the two disagree
    // its reading and this walk part ways, so they must agree.
    const int64_t taken = valueBytes(in, type, size, littleEndian);
    if (taken >= 0 && taken != size)
      throw ImageIoError(
          fmt::format("{}: header attribute '{}' of type {} claims {} bytes but "
                      "its value takes at least {} (damaged)",
                      source, name, type, size, taken));
    in.seekg(valueStart + static_cast<uint64_t>(size));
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
