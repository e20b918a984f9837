// decodeExrTile: a tile's header is checked against what the receiver expects before anything is
// decoded, and a header that differs is refused naming its field.
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/exr_memory_stream.h"
#include "renderer/image_io/image_io_error.h"
#include "tests/image_io/allocation_counter.h"
#include "tests/image_io/test_support.h"
#include "tests/support/oversized_exr.h"

namespace tessera {
namespace {

const std::vector<std::string> kRgba = {"R", "G", "B", "A"};

ExrTileExpectation expectTile(int x0, int y0, int width, int height) {
  ExrTileExpectation expected;
  expected.dataWindow = Imath::Box2i({x0, y0}, {x0 + width - 1, y0 + height - 1});
  expected.channels = kRgba;
  return expected;
}

std::string refusal(const std::string& bytes, const ExrTileExpectation& expected) {
  try {
    decodeExrTile(bytes, expected);
  } catch (const ImageIoError& e) {
    return e.what();
  }
  return "(decoded)";
}

std::string tiledExr(int width, int height) {
  const Imath::Box2i window({0, 0}, {width - 1, height - 1});
  Imf::Header header(window, window);
  for (const auto& name : kRgba) header.channels().insert(name, Imf::Channel(Imf::HALF));
  header.setTileDescription(Imf::TileDescription(8, 8));
  std::vector<Imath::half> pixels(static_cast<size_t>(width) * height * 4);
  Imf::FrameBuffer frame;
  for (size_t c = 0; c < 4; ++c)
    frame.insert(kRgba[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(pixels.data() + c),
                                      4 * sizeof(Imath::half), 4 * sizeof(Imath::half) * width));
  MemoryOStream stream;
  {
    Imf::TiledOutputFile file(stream, header);
    file.setFrameBuffer(frame);
    file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
  }
  return stream.take();
}

TEST(ExrTileDecodeTest, TheExpectedTileDecodesToWhatDecodeExrGives) {
  const std::string bytes =
      encodeExr(testing::randomImage(24, 16, kRgba), {32, 16}, {.pixelType = ExrPixelType::Float})
          .bytes;
  const ExrImage tile = decodeExrTile(bytes, expectTile(32, 16, 24, 16));
  const ExrImage reference = decodeExr(bytes);
  EXPECT_EQ(tile.origin, reference.origin);
  EXPECT_EQ(tile.image.channels, kRgba);
  EXPECT_EQ(tile.image.pixels, reference.image.pixels);
}

TEST(ExrTileDecodeTest, EveryHeaderFieldThatDiffersIsNamed) {
  const ImageBuffer image = testing::randomImage(24, 16, kRgba);
  const ExrTileExpectation expected = expectTile(0, 0, 24, 16);
  const std::string good = encodeExr(image, {0, 0}).bytes;
  ASSERT_EQ(refusal(good, expected), "(decoded)");

  EXPECT_EQ(refusal(encodeExr(image, {32, 16}).bytes, expected),
            "EXR tile: dataWindow: (32, 16) - (55, 31), expected (0, 0) - (23, 15)");
  EXPECT_EQ(refusal(encodeExr(testing::randomImage(23, 16, kRgba), {0, 0}).bytes, expected),
            "EXR tile: dataWindow: (0, 0) - (22, 15), expected (0, 0) - (23, 15)");
  EXPECT_EQ(
      refusal(encodeExr(testing::randomImage(24, 16, {"R", "G", "B"}), {0, 0}).bytes, expected),
      "EXR tile: channels: [B, G, R], expected [R, G, B, A]");
  EXPECT_EQ(
      refusal(encodeExr(testing::randomImage(24, 16, {"R", "G", "B", "A", "Z"}), {0, 0}).bytes,
              expected),
      "EXR tile: channels: [A, B, G, R, Z], expected [R, G, B, A]");
  EXPECT_EQ(refusal(encodeExr(image, {0, 0}, {.compression = ExrCompression::Piz}).bytes, expected),
            "EXR tile: compression: piz, expected zip");
  ExrTileExpectation halfOnly = expected;
  halfOnly.floatAllowed = false;
  EXPECT_EQ(refusal(encodeExr(image, {0, 0}, {.pixelType = ExrPixelType::Float}).bytes, halfOnly),
            "EXR tile: channels: 'A' stores float, expected half");
  ExrTileExpectation floatOnly = expected;
  floatOnly.halfAllowed = false;
  EXPECT_EQ(refusal(good, floatOnly), "EXR tile: channels: 'A' stores half, expected float");
  EXPECT_EQ(refusal(tiledExr(24, 16), expected),
            "EXR tile: tiles: the image is stored in tiles, expected scanlines");
  // The version field's flags (byte 5 holds bits 8-15): deep data, several parts.
  std::string deep = good, multiPart = good;
  deep[5] |= 0x08;
  multiPart[5] |= 0x10;
  EXPECT_EQ(refusal(deep, expected).rfind("EXR tile: version: flags 0x800 mark a deep", 0), 0u)
      << refusal(deep, expected);
  EXPECT_EQ(refusal(multiPart, expected).rfind("EXR tile: version: flags 0x1000", 0), 0u)
      << refusal(multiPart, expected);
}

TEST(ExrTileDecodeTest, AHeaderClaimingAHugeImageIsRefusedBeforeItsPixelsCostAnything) {
  // 4096 x 4096 in one channel: within decodeExr's tile limits (16 Mi samples), about 50 kB of
  // upload, 64 MiB of floats once decoded.
  const std::string bytes = testing::oversizedExr(4096, 4096);
  EXPECT_LT(bytes.size(), 100'000u);

  testing::resetPeakHeapBytes();
  size_t before = testing::liveHeapBytes();
  EXPECT_EQ(refusal(bytes, expectTile(0, 0, 32, 32)),
            "EXR tile: dataWindow: (0, 0) - (4095, 4095), expected (0, 0) - (31, 31)");
  const size_t refusedPeak = testing::peakHeapBytes() - before;
  EXPECT_LT(refusedPeak, size_t{256} << 10) << refusedPeak << " bytes";

  // What trusting the header costs: decodeExr with the limits the intake used to apply.
  testing::resetPeakHeapBytes();
  before = testing::liveHeapBytes();
  EXPECT_EQ(decodeExr(bytes, kTileReadLimits).image.width, 4096);
  const size_t decodedPeak = testing::peakHeapBytes() - before;
  EXPECT_GT(decodedPeak, size_t{64} << 20) << decodedPeak << " bytes";
  std::printf("a %zu-byte upload: refused at %zu bytes of heap, decoded at %zu\n", bytes.size(),
              refusedPeak, decodedPeak);
}

TEST(ExrTileDecodeTest, AnAttributeWhoseSizeFieldDisagreesWithItsValueIsRefused) {
  // Found by fuzz_exr_tile: a channel list whose size field says 0. OpenEXR reads the list by its
  // entries, a walk by size fields reads them as further attributes, and the two part ways: an
  // attribute only OpenEXR saw claimed about 2 GB, which it allocated before the data ran out.
  std::ifstream file(std::string(TESSERA_SOURCE_DIR) +
                         "/tests/fuzz/regressions/fuzz_exr_tile/"
                         "chlist_size_zero_hides_a_huge_opaque_attribute",
                     std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(file), {});
  ASSERT_EQ(bytes.size(), 1509u);
  testing::resetPeakHeapBytes();
  const size_t before = testing::liveHeapBytes();
  EXPECT_EQ(refusal(bytes, expectTile(0, 0, 24, 16)),
            "EXR tile: header attribute 'channels' of type chlist claims 0 bytes but its value "
            "takes at least 18 (damaged)");
  EXPECT_LT(testing::peakHeapBytes() - before, size_t{1} << 20);
  // The general reader walks the same way.
  EXPECT_THROW(decodeExr(bytes), ImageIoError);
  // And a size field larger than the channel list is refused too.
  std::string good = encodeExr(testing::randomImage(24, 16, kRgba), {0, 0}).bytes;
  const size_t sizeField = good.find("chlist") + 7;
  good[sizeField] = static_cast<char>(good[sizeField] + 4);
  EXPECT_NE(refusal(good, expectTile(0, 0, 24, 16)).find("of type chlist claims 77 bytes"),
            std::string::npos)
      << refusal(good, expectTile(0, 0, 24, 16));
}

// Found by fuzz_exr_tile: a preview attribute's 32-bit width and height multiplied past 64 bits
// (undefined behaviour: gcc's build refused it saying the value takes "-34359738356" bytes).
TEST(ExrTileDecodeTest, APreviewClaimingMoreThan64BitsOfPixelsIsRefused) {
  const std::string good = encodeExr(testing::randomImage(24, 16, kRgba), {0, 0}).bytes;
  auto withPreview = [&good](uint32_t width, uint32_t height) {
    std::string attribute("preview\0preview\0", 16);
    const uint32_t fields[] = {16, width, height, 0, 0};  // size field, then the value
    for (uint32_t field : fields)
      for (int shift = 0; shift < 32; shift += 8) attribute += static_cast<char>(field >> shift);
    return good.substr(0, 8) + attribute + good.substr(8);
  };
  EXPECT_EQ(refusal(withPreview(0xffffffff, 0xffffffff), expectTile(0, 0, 24, 16)),
            "EXR tile: header attribute 'preview' of type preview claims 16 bytes but its value "
            "takes at least 9223372036854775807 (damaged)");
  EXPECT_EQ(refusal(withPreview(65536, 65536), expectTile(0, 0, 24, 16)),
            "EXR tile: header attribute 'preview' of type preview claims 16 bytes but its value "
            "takes at least 17179869192 (damaged)");
  // A preview whose pixels fill its size field passes the walk (the inserted bytes then move the
  // pixel data away from the offsets the file records).
  EXPECT_EQ(refusal(withPreview(1, 2), expectTile(0, 0, 24, 16)).find("header attribute"),
            std::string::npos);
}

TEST(ExrTileDecodeTest, AnEmptyExpectationIsRefused) {
  ExrTileExpectation none = expectTile(0, 0, 24, 16);
  none.channels.clear();
  EXPECT_THROW(decodeExrTile(encodeExr(testing::randomImage(24, 16, kRgba), {0, 0}).bytes, none),
               ImageIoError);
}

}  // namespace
}  // namespace tessera
