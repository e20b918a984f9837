#include "renderer/image_io/quantize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

const DisplayMapping kRound{.dither = Dither::None};

uint8_t byteOf(float linear, DisplayMapping mapping = kRound) {
  ImageBuffer pixel(1, 1, {"R", "G", "B"});
  pixel.pixels = {linear, linear, linear};
  return quantize(pixel, mapping).pixels[0];
}

TEST(QuantizeTest, SrgbTransferHasItsKnownValues) {
  EXPECT_EQ(srgbEncode(0.0f), 0.0f);
  EXPECT_NEAR(srgbEncode(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgbEncode(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(srgbEncode(0.18f), 0.461356f, 1e-5f);  // middle grey
  // The linear segment near black, and the two pieces meeting at its end.
  EXPECT_FLOAT_EQ(srgbEncode(0.001f), 0.01292f);
  EXPECT_FLOAT_EQ(srgbEncode(0.003f), 12.92f * 0.003f);
  // The pieces meet at the knee: one float step above it rises by about the slope times the
  // step (12.7 on the power side, 12.92 on the linear one, as the standard has it), no jump.
  const float knee = 0.0031308f, above = 0.0031309f;
  EXPECT_GT(srgbEncode(above), srgbEncode(knee));
  EXPECT_LT(srgbEncode(above) - srgbEncode(knee), 13.0f * (above - knee));

  EXPECT_EQ(byteOf(0.0f), 0);
  EXPECT_EQ(byteOf(1.0f), 255);
  EXPECT_EQ(byteOf(0.5f), 188);    // 0.7354 * 255 = 187.52
  EXPECT_EQ(byteOf(0.002f), 7);    // linear segment: 12.92 * 0.002 * 255 = 6.59
  EXPECT_EQ(byteOf(0.0001f), 0);   // 0.33 of a level
  EXPECT_EQ(byteOf(0.00025f), 1);  // 0.82 of a level
}

TEST(QuantizeTest, TransferIsMonotoneAndClampsOutOfRangeValues) {
  float previous = -1.0f;
  for (int i = 0; i <= 4096; ++i) {
    const float encoded = displayEncode(i / 4096.0f, {});
    ASSERT_GE(encoded, previous);
    previous = encoded;
  }
  EXPECT_EQ(byteOf(-3.0f), 0);
  EXPECT_EQ(byteOf(40.0f), 255);
  EXPECT_EQ(byteOf(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(byteOf(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(QuantizeTest, PlainGammaAndExposure) {
  const DisplayMapping gamma22{
      .transfer = TransferFunction::Gamma, .gamma = 2.2f, .dither = Dither::None};
  EXPECT_EQ(byteOf(0.5f, gamma22), 186);  // 0.5^(1/2.2) = 0.7297 -> 186.1
  const DisplayMapping linear{
      .transfer = TransferFunction::Gamma, .gamma = 1.0f, .dither = Dither::None};
  EXPECT_EQ(byteOf(0.2f, linear), 51);
  // One stop of exposure doubles the linear value.
  DisplayMapping brighter = kRound;
  brighter.exposureStops = 1.0f;
  for (float v : {0.01f, 0.1f, 0.25f, 0.4f}) EXPECT_EQ(byteOf(v, brighter), byteOf(2 * v));
  brighter.exposureStops = -2.0f;
  EXPECT_EQ(byteOf(0.8f, brighter), byteOf(0.2f));
}

TEST(QuantizeTest, BayerMatrixIsAPermutationOfAllSixtyFourThresholds) {
  // A constant level k + 0.5 in an 8x8 block: exactly the cells with threshold >= 0.5 round up.
  std::vector<float> levels(64, 100.5f);
  const auto out = quantizeLevels(levels, 8, 8, 1, Dither::Ordered);
  EXPECT_EQ(std::count(out.begin(), out.end(), 101), 32);
  EXPECT_EQ(std::count(out.begin(), out.end(), 100), 32);
  // Sweeping the fraction f from 0 to 1 turns the cells on one at a time: 64 distinct steps.
  std::set<int> counts;
  for (int k = 0; k < 64; ++k) {
    std::fill(levels.begin(), levels.end(), 10.0f + (k + 0.5f) / 64.0f);
    const auto o = quantizeLevels(levels, 8, 8, 1, Dither::Ordered);
    counts.insert(static_cast<int>(std::count(o.begin(), o.end(), 11)));
  }
  EXPECT_EQ(counts.size(), 64u);
}

TEST(QuantizeTest, OrderedDitherOfARampIsMonotoneOnAverageAndUnbiased) {
  const int width = 1024, height = 16;
  std::vector<float> levels(width * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) levels[y * width + x] = 255.0f * x / (width - 1);
  const auto out = quantizeLevels(levels, width, height, 1, Dither::Ordered);
  double previous = -1.0;
  for (int bx = 0; bx < width; bx += 8) {  // 8 columns x 16 rows: two full Bayer periods
    double dithered = 0.0, exact = 0.0;
    for (int y = 0; y < height; ++y)
      for (int x = bx; x < bx + 8; ++x)
        dithered += out[y * width + x], exact += levels[y * width + x];
    dithered /= 8 * height, exact /= 8 * height;
    ASSERT_GE(dithered, previous) << "block at x = " << bx;
    // Thresholds (k + 0.5) / 64 average to 0.5: the block mean misses by under one cell's
    // worth (1/64 level) plus the ramp's change across the block.
    ASSERT_NEAR(dithered, exact, 1.0 / 64 + 8 * 255.0 / (width - 1)) << "block at x = " << bx;
    previous = dithered;
  }
}

double mean(const std::vector<uint8_t>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

TEST(QuantizeTest, FloydSteinbergKeepsTheMeanOfConstantGrayWhereRoundingIsBiased) {
  for (DisplayMapping mapping : {DisplayMapping{.dither = Dither::FloydSteinberg},
                                 DisplayMapping{.transfer = TransferFunction::Gamma,
                                 .gamma = 1.0f,
                                 .dither = Dither::FloydSteinberg}}) {
    ImageBuffer gray(64, 64, {"R", "G", "B"});
    std::fill(gray.pixels.begin(), gray.pixels.end(), 0.3f);
    const double exact = 255.0 * displayEncode(0.3f, mapping);  // 148.88 (sRGB), 76.5 (linear)
    const Image8 diffused = quantize(gray, mapping);
    DisplayMapping rounding = mapping;
    rounding.dither = Dither::None;
    const Image8 rounded = quantize(gray, rounding);
    EXPECT_GT(std::fabs(mean(rounded.pixels) - exact), 0.1);    // every pixel off the same way
    EXPECT_LT(std::fabs(mean(diffused.pixels) - exact), 0.02);  // far inside 0.5 of a level
    for (uint8_t v : diffused.pixels) {  // only the two levels around the value
      ASSERT_GE(v, std::floor(exact));
      ASSERT_LE(v, std::ceil(exact));
    }
  }
}

TEST(QuantizeTest, FloydSteinbergFollowsAGradientWithoutBanding) {
  // A slow ramp spanning 4 levels over 256 pixels: rounding gives 4 flat bands; error diffusion
  // keeps every 16-pixel run's mean within half a level of the exact ramp.
  const int width = 256, height = 8;
  std::vector<float> levels(width * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) levels[y * width + x] = 60.0f + 4.0f * x / width;
  const auto out = quantizeLevels(levels, width, height, 1, Dither::FloydSteinberg);
  for (int y = 1; y < height; ++y)
    for (int bx = 0; bx < width; bx += 16) {
      double sum = 0, exact = 0;
      for (int x = bx; x < bx + 16; ++x) sum += out[y * width + x], exact += levels[y * width + x];
      ASSERT_NEAR(sum / 16, exact / 16, 0.5) << "row " << y << " run at " << bx;
    }
}

TEST(QuantizeTest, AlphaIsStraightAndGrayIsReplicated) {
  ImageBuffer premultiplied(1, 1, {"R", "G", "B", "A"});
  premultiplied.pixels = {0.25f, 0.0f, 0.5f, 0.5f};  // straight colour (0.5, 0, 1)
  const Image8 rgba = quantize(premultiplied, kRound, true);
  EXPECT_EQ(rgba.channels, 4);
  EXPECT_EQ(rgba.pixels, (std::vector<uint8_t>{188, 0, 255, 128}));

  ImageBuffer transparent(1, 1, {"R", "G", "B", "A"});
  transparent.pixels = {0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(quantize(transparent, kRound, true).pixels, (std::vector<uint8_t>{0, 0, 0, 0}));

  ImageBuffer opaque(1, 1, {"R", "G", "B"});
  opaque.pixels = {1.0f, 1.0f, 1.0f};
  EXPECT_EQ(quantize(opaque, kRound, true).pixels, (std::vector<uint8_t>{255, 255, 255, 255}));

  ImageBuffer grey(2, 1, {"Y"});
  grey.pixels = {0.5f, 1.0f};
  EXPECT_EQ(quantize(grey, kRound).pixels, (std::vector<uint8_t>{188, 188, 188, 255, 255, 255}));
}

TEST(QuantizeTest, ImagesWithoutColourAreRefused) {
  ImageBuffer depth(2, 2, {"Z"});
  try {
    quantize(depth, {});
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("has channels Z but needs R, G, B or Y"),
              std::string::npos)
        << e.what();
  }
  ImageBuffer broken(2, 2, {"R", "G", "B"});
  broken.pixels.resize(5);
  EXPECT_THROW(quantize(broken, {}), ImageIoError);
}

}  // namespace
}  // namespace tessera
