#include "scheduler/sample_pass_merge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tessera::scheduler {
namespace {

const std::vector<std::string> kChannels{"R",         "G",          "B",          "A",
                                         "Z",         "N.X",        "N.Y",        "N.Z",
                                         "samples.Y", "variance.R", "variance.G", "variance.B"};

ImageBuffer pass(float value, float z, float nx, float samples, float variance) {
  ImageBuffer image(2, 1, kChannels);
  for (int x = 0; x < 2; ++x) {
    const float values[] = {value,  value / 2, value / 4, 1,        z,        nx,
                            1 - nx, 0,         samples,   variance, variance, variance};
    for (size_t c = 0; c < kChannels.size(); ++c) image.at(x, 0, c) = values[c];
  }
  return image;
}

TEST(SamplePassMerge, ChannelsCombineAsOneRenderOfAllTheSamplesWould) {
  const ImageBuffer a = pass(1.0f, 5.0f, 1.0f, 16, 0.04f);
  const ImageBuffer b = pass(4.0f, 3.0f, 0.0f, 48, 0.01f);
  const ImageBuffer m = mergeSamplePasses({{&a, 16}, {&b, 48}});
  EXPECT_FLOAT_EQ(m.at(0, 0, 0), (16 * 1.0f + 48 * 4.0f) / 64);  // mean weighted by samples
  EXPECT_FLOAT_EQ(m.at(0, 0, 1), (16 * 0.5f + 48 * 2.0f) / 64);
  EXPECT_FLOAT_EQ(m.at(1, 0, 3), 1.0f);  // alpha
  EXPECT_FLOAT_EQ(m.at(0, 0, 4), 3.0f);  // nearest depth
  const double nx = 0.25, ny = 0.75, length = std::sqrt(nx * nx + ny * ny);
  EXPECT_FLOAT_EQ(m.at(0, 0, 5), static_cast<float>(nx / length));  // normal renormalised
  EXPECT_FLOAT_EQ(m.at(0, 0, 6), static_cast<float>(ny / length));
  EXPECT_FLOAT_EQ(m.at(0, 0, 8), 64.0f);  // sample counts add
  EXPECT_FLOAT_EQ(m.at(0, 0, 9), (256 * 0.04f + 2304 * 0.01f) / 4096);
}

TEST(SamplePassMerge, DepthOfAPassThatHitNothingIsIgnored) {
  const ImageBuffer a = pass(1, 0, 1, 8, 0);
  const ImageBuffer b = pass(1, 7, 1, 8, 0);
  EXPECT_FLOAT_EQ(mergeSamplePasses({{&a, 8}, {&b, 8}}).at(0, 0, 4), 7.0f);
  EXPECT_FLOAT_EQ(mergeSamplePasses({{&a, 8}, {&a, 8}}).at(0, 0, 4), 0.0f);
}

TEST(SamplePassMerge, OnePassIsReturnedUnchanged) {
  const ImageBuffer a = pass(0.3f, 2, 1, 16, 0.5f);
  EXPECT_EQ(mergeSamplePasses({{&a, 16}}).pixels, a.pixels);
}

TEST(SamplePassMerge, MismatchedPassesAreRefused) {
  const ImageBuffer a = pass(1, 1, 1, 8, 0);
  ImageBuffer wider(3, 1, kChannels);
  ImageBuffer fewer(2, 1, {"R", "G", "B", "A"});
  EXPECT_THROW(mergeSamplePasses({}), std::invalid_argument);
  EXPECT_THROW(mergeSamplePasses({{&a, 8}, {&wider, 8}}), std::invalid_argument);
  EXPECT_THROW(mergeSamplePasses({{&a, 8}, {&fewer, 8}}), std::invalid_argument);
  EXPECT_THROW(mergeSamplePasses({{&a, 8}, {&a, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace tessera::scheduler
