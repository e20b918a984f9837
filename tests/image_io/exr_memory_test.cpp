#include "renderer/image_io/exr_memory.h"

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "renderer/image_io/image_io_error.h"
#include "tests/image_io/test_support.h"

namespace tessera {
namespace {

using testing::randomImage;

const std::vector<std::string> kRgba = {"R", "G", "B", "A"};

bool sameContent(const ExrImage& a, const ExrImage& b) {
  return a.origin == b.origin && a.displayWindow == b.displayWindow &&
         a.storedType == b.storedType && a.image.width == b.image.width &&
         a.image.height == b.image.height && a.image.channels == b.image.channels &&
         a.image.pixels.size() == b.image.pixels.size() &&
         std::memcmp(a.image.pixels.data(), b.image.pixels.data(),
                     a.image.pixels.size() * sizeof(float)) == 0;
}

TEST(ExrMemoryTest, FloatRoundTripIsExactAndKeepsTheTileOrigin) {
  const ImageBuffer tile = randomImage(16, 8, {"R", "G", "B", "A", "Z", "N.X"}, 1e5f);
  const Imath::V2i origin(48, 32);
  const EncodedExr encoded = encodeExr(tile, origin, {.pixelType = ExrPixelType::Float});
  const ExrImage back = decodeExr(encoded.bytes);
  EXPECT_EQ(back.origin, origin);
  EXPECT_EQ(back.dataWindow(), Imath::Box2i(Imath::V2i(48, 32), Imath::V2i(63, 39)));
  EXPECT_EQ(back.displayWindow, back.dataWindow());  // no frame given
  EXPECT_EQ(back.storedType, ExrPixelType::Float);
  EXPECT_EQ(back.image.channels, tile.channels);
  EXPECT_EQ(back.image.pixels, tile.pixels);
}

TEST(ExrMemoryTest, HalfRoundTripGivesExactlyTheHalfValues) {
  const ImageBuffer tile = randomImage(13, 7, kRgba, 300.0f);
  const Imath::Box2i frame(Imath::V2i(0, 0), Imath::V2i(1919, 1079));
  const ExrImage back = decodeExr(encodeExr(tile, {1900, 1070}, {}, frame).bytes);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  EXPECT_EQ(back.displayWindow, frame);
  EXPECT_EQ(back.origin, Imath::V2i(1900, 1070));
  for (size_t i = 0; i < tile.pixels.size(); ++i)
    ASSERT_EQ(back.image.pixels[i], static_cast<float>(Imath::half(tile.pixels[i])));
}

TEST(ExrMemoryTest, OverflowAndNonFiniteRulesApplyToTilesToo) {
  ImageBuffer tile(2, 1, {"Y"});
  tile.pixels = {1.0e6f, std::numeric_limits<float>::quiet_NaN()};
  const EncodedExr encoded = encodeExr(tile, {0, 0});
  EXPECT_TRUE(encoded.report.switchedToFloat);
  EXPECT_EQ(encoded.report.nonFiniteReplaced, 1u);
  EXPECT_EQ(decodeExr(encoded.bytes).image.pixels, (std::vector<float>{1.0e6f, 0.0f}));
}

TEST(ExrMemoryTest, EveryTruncationThrows) {
  for (ExrCompression compression :
       {ExrCompression::Zip, ExrCompression::Piz, ExrCompression::None}) {
    const std::string bytes =
        encodeExr(randomImage(8, 8, kRgba), {64, 0}, {.compression = compression}).bytes;
    for (size_t length = 0; length < bytes.size(); ++length) {
      try {
        decodeExr(std::string_view(bytes).substr(0, length));
        ADD_FAILURE() << toString(compression) << ": prefix of " << length << " of " << bytes.size()
                      << " bytes decoded";
      } catch (const ImageIoError& e) {
        ASSERT_EQ(std::string(e.what()).rfind("EXR bytes: ", 0), 0u) << e.what();
      }
    }
  }
}

// Bytes up to the end of the EXR header: magic and version, then (name, type, size, value)
// attributes until an empty name.
size_t headerLength(const std::string& bytes) {
  size_t at = 8;
  while (bytes.at(at) != '\0') {
    at = bytes.find('\0', at) + 1;  // name
    at = bytes.find('\0', at) + 1;  // type
    int32_t size;
    std::memcpy(&size, bytes.data() + at, sizeof size);
    at += sizeof size + static_cast<size_t>(size);
  }
  return at + 1;
}

// Every single-bit flip either throws ImageIoError or changes nothing that the decoder returns;
// the latter only inside header attributes the decoder does not use. A flip in the offset table
// or the pixel data always throws: a damaged tile is never accepted as good.
TEST(ExrMemoryTest, EveryBitFlipThrowsOrDecodesToTheSameTile) {
  const ExrReadLimits tileLimits{.maxSamples = 8 * 6 * 4, .maxChannels = 4};
  for (ExrCompression compression :
       {ExrCompression::Zip, ExrCompression::Piz, ExrCompression::None}) {
    const EncodedExr encoded =
        encodeExr(randomImage(8, 6, kRgba), {16, 24}, {.compression = compression});
    const ExrImage original = decodeExr(encoded.bytes);
    const size_t header = headerLength(encoded.bytes);
    uint64_t firstChunk;
    std::memcpy(&firstChunk, encoded.bytes.data() + header, sizeof firstChunk);
    ASSERT_LT(firstChunk, encoded.bytes.size());
    size_t thrown = 0;
    std::string damaged = encoded.bytes;
    for (size_t bit = 0; bit < damaged.size() * 8; ++bit) {
      damaged[bit / 8] ^= static_cast<char>(1 << (bit % 8));
      try {
        const ExrImage decoded = decodeExr(damaged, tileLimits);
        ASSERT_TRUE(sameContent(decoded, original))
            << toString(compression) << ": flipped bit " << bit << " gave a different tile";
        // OpenEXR rebuilds a damaged offset table by scanning the chunks, so only flips before
        // the first chunk may be harmless.
        ASSERT_LT(bit / 8, firstChunk) << toString(compression) << ": flip in pixel data accepted";
      } catch (const ImageIoError&) {
        ++thrown;
      }
      damaged[bit / 8] ^= static_cast<char>(1 << (bit % 8));
    }
    EXPECT_GE(thrown, (damaged.size() - firstChunk) * 8) << toString(compression);
  }
}

TEST(ExrMemoryTest, RawPixelFlipsAreCaughtByTheDigest) {
  // Without compression OpenEXR cannot notice a flipped pixel bit; the digest must.
  const ImageBuffer tile = randomImage(8, 8, kRgba);
  const std::string bytes = encodeExr(tile, {0, 0}, {.compression = ExrCompression::None}).bytes;
  const size_t pixelBytes = tile.pixels.size() * sizeof(Imath::half);
  for (size_t i = bytes.size() - pixelBytes; i < bytes.size(); i += 7) {
    std::string damaged = bytes;
    damaged[i] ^= 0x10;
    EXPECT_THROW(decodeExr(damaged), ImageIoError) << "byte " << i;
  }
}

TEST(ExrMemoryTest, GarbageAndEmptyBytesThrow) {
  EXPECT_THROW(decodeExr(""), ImageIoError);
  std::mt19937 rng(3);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  EXPECT_THROW(decodeExr(garbage), ImageIoError);
  // A valid magic number followed by garbage.
  garbage[0] = 0x76, garbage[1] = 0x2f, garbage[2] = 0x31, garbage[3] = 0x01;
  EXPECT_THROW(decodeExr(garbage), ImageIoError);
}

TEST(ExrMemoryTest, LimitsAreCheckedBeforeAllocating) {
  const std::string bytes = encodeExr(randomImage(32, 32, kRgba), {0, 0}).bytes;
  try {
    decodeExr(bytes, {.maxSamples = 1000, .maxChannels = 8});
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("exceed the limit of 1000 samples"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decodeExr(bytes, {.maxSamples = 1 << 20, .maxChannels = 3}), ImageIoError);
  EXPECT_NO_THROW(decodeExr(bytes, {.maxSamples = 32 * 32 * 4, .maxChannels = 4}));
}

}  // namespace
}  // namespace tessera
