// Sample passes continue a pixel's sequence, and the tile statistics estimate the error that
// `tessera compare` measures.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "renderer/prepared_frame.h"
#include "renderer/scene_loader.h"
#include "renderer/tile_renderer.h"

namespace tessera {
namespace {

v1::Scene distributedEffects(int width, int height, uint32_t spp) {
  v1::Scene s =
      loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/distributed-effects.txtpb");
  s.mutable_camera()->set_width(width);
  s.mutable_camera()->set_height(height);
  s.mutable_render()->set_samples_per_pixel(spp);
  return s;
}

// compare's relMSE (docs/ACCURACY.md) over the RGB channels.
double relMse(const ImageBuffer& test, const ImageBuffer& reference) {
  double sum = 0;
  for (int y = 0; y < test.height; ++y)
    for (int x = 0; x < test.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double r = reference.at(x, y, c), d = test.at(x, y, c) - r;
        sum += d * d / (r * r + kRelativeErrorEpsilon);
      }
  return sum / (3.0 * test.width * test.height);
}

TEST(SamplePass, PassesMergedBySampleCountEqualOneRenderOfAllTheirSamples) {
  const auto frame = prepareFrame(distributedEffects(64, 48, 16), ".", 0);
  const PixelRect rect{16, 8, 48, 40};
  const ImageBuffer whole = renderRect(*frame, rect);
  const ImageBuffer first = renderRect(*frame, rect, nullptr, nullptr, SampleRange{0, 4});
  const ImageBuffer rest = renderRect(*frame, rect, nullptr, nullptr, SampleRange{4, 16});
  const ImageBuffer same = renderRect(*frame, rect, nullptr, nullptr, SampleRange{0, 16});
  EXPECT_EQ(same.pixels, whole.pixels);  // the range [0, spp) is the scene's own render
  double worst = 0;
  bool differs = false;
  for (int y = 0; y < whole.height; ++y)
    for (int x = 0; x < whole.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double merged = (4.0 * first.at(x, y, c) + 12.0 * rest.at(x, y, c)) / 16;
        const double expected = whole.at(x, y, c);
        worst = std::max(worst, std::abs(merged - expected) / std::max(std::abs(expected), 1e-3));
        differs |= first.at(x, y, c) != rest.at(x, y, c);
      }
  EXPECT_TRUE(differs);    // the passes took different samples...
  EXPECT_LT(worst, 1e-6);  // ...which together are exactly the render's, up to float rounding
}

TEST(SamplePass, StatisticsEstimateTheRelMseAgainstAConvergedReference) {
  const auto frame = prepareFrame(distributedEffects(64, 48, 16), ".", 0);
  const PixelRect rect{0, 8, 64, 40};
  const ImageBuffer reference = renderRect(*frame, rect, nullptr, nullptr, SampleRange{0, 2048});
  for (uint32_t spp : {16u, 64u}) {
    TileStatistics statistics;
    const ImageBuffer tile =
        renderRect(*frame, rect, nullptr, nullptr, SampleRange{0, spp}, &statistics);
    const double measured = relMse(tile, reference);
    EXPECT_EQ(statistics.pixels, 64u * 32u);
    EXPECT_EQ(statistics.samples, 64u * 32u * spp);
    EXPECT_EQ(statistics.pixelsWithoutEstimate, 0u);
    // An estimate, not a measurement: within a factor of two of the error it predicts.
    EXPECT_GT(statistics.relativeError, measured / 2) << spp << " spp";
    EXPECT_LT(statistics.relativeError, measured * 2) << spp << " spp";
    std::printf("%u spp: estimated relMSE %.4g, measured %.4g\n", spp, statistics.relativeError,
                measured);
  }
}

TEST(SamplePass, StatisticsDoNotDependOnTheThreadCount) {
  const auto frame = prepareFrame(distributedEffects(64, 48, 8), ".", 0);
  TileStatistics one, two;
  tbb::task_arena(1).execute([&] {
    renderRect(*frame, {0, 0, 64, 48}, nullptr, nullptr, std::nullopt, &one);
  });
  tbb::task_arena(2).execute([&] {
    renderRect(*frame, {0, 0, 64, 48}, nullptr, nullptr, std::nullopt, &two);
  });
  EXPECT_EQ(one.relativeError, two.relativeError);
  EXPECT_EQ(one.samples, two.samples);
  EXPECT_GT(one.relativeError, 0);
}

TEST(SamplePass, PixelsWithOneSampleHaveNoVarianceEstimate) {
  // A 2 x 1 tile of grey pixels: one with samples 0 and 2 (mean 1, unbiased variance 2, variance
  // of the mean 1), one with a single sample of 1; the reference of each is the median of the
  // two means, 1.
  std::vector<PixelSums> pixels(2);
  for (int c = 0; c < 3; ++c) {
    pixels[0].sum[c] = 2;
    pixels[0].sumSquares[c] = 4;
    pixels[1].sum[c] = 1;
    pixels[1].sumSquares[c] = 1;
  }
  pixels[0].count = 2;
  pixels[1].count = 1;
  const TileStatistics statistics = tileStatistics(pixels, 2, 1);
  EXPECT_EQ(statistics.pixelsWithoutEstimate, 1u);
  EXPECT_EQ(statistics.samples, 3u);
  EXPECT_DOUBLE_EQ(statistics.relativeError, 1.0 / (1 + kRelativeErrorEpsilon));
}

TEST(SamplePass, AFireflyIsMeasuredAgainstItsNeighboursNotItsOwnMean) {
  // 3 x 3 pixels of 4 samples of 0.5; the centre caught one sample of 50.5 instead.
  std::vector<PixelSums> pixels(9);
  for (auto& p : pixels) {
    p.count = 4;
    for (int c = 0; c < 3; ++c) {
      p.sum[c] = 2;
      p.sumSquares[c] = 1;
    }
  }
  for (int c = 0; c < 3; ++c) {
    pixels[4].sum[c] = 1.5 + 50.5;
    pixels[4].sumSquares[c] = 0.75 + 50.5 * 50.5;
  }
  const TileStatistics statistics = tileStatistics(pixels, 3, 3);
  // Centre: mean 13, unbiased variance (sum of squares - sum * mean) / 3, of the mean / 4,
  // against the mean of the nine pixels' means, 17 / 9 (its own 13 would call it far quieter).
  const double variance = (0.75 + 50.5 * 50.5 - 52 * 13) / 3;
  const double reference = 17.0 / 9;
  const double centre = variance / 4 / (reference * reference + kRelativeErrorEpsilon);
  EXPECT_DOUBLE_EQ(statistics.relativeError, centre / 9);
  EXPECT_THROW(tileStatistics(pixels, 2, 2), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
