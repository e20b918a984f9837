#include "scheduler/sample_pass_decision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace tessera::scheduler {
namespace {

const AdaptiveTarget kTarget{0.01, 256};

TEST(SamplePassDecision, TileAtOrBelowTheTargetGetsNoPass) {
  EXPECT_EQ(nextSamplePass({{0, 16, 0.01}}, kTarget), std::nullopt);
  EXPECT_EQ(nextSamplePass({{0, 16, 0.002}}, kTarget), std::nullopt);
}

TEST(SamplePassDecision, PassContinuesTheSequenceToThePredictedPowerOfTwo) {
  // 1.5x the target: doubling predicts enough (error falls as 1 / samples).
  EXPECT_EQ(nextSamplePass({{0, 16, 0.015}}, kTarget), (SamplePass{16, 32}));
  // 3x: 48 samples predicted, the next power-of-two multiple is 64.
  EXPECT_EQ(nextSamplePass({{0, 16, 0.03}}, kTarget), (SamplePass{16, 64}));
  // Exactly 2x needs exactly twice the samples.
  EXPECT_EQ(nextSamplePass({{0, 16, 0.02}}, kTarget), (SamplePass{16, 32}));
}

TEST(SamplePassDecision, GrowthPerPassIsBoundedSoANoisyEstimateCannotOvershoot) {
  EXPECT_EQ(nextSamplePass({{0, 16, 100.0}}, kTarget), (SamplePass{16, 16 * kMaxPassGrowth}));
}

TEST(SamplePassDecision, CapOnSamplesPerPixelClipsAndThenStops) {
  const AdaptiveTarget capped{0.01, 24};
  EXPECT_EQ(nextSamplePass({{0, 16, 0.03}}, capped), (SamplePass{16, 24}));
  EXPECT_EQ(nextSamplePass({{0, 16, 0.03}, {16, 24, 0.05}}, capped), std::nullopt);
}

TEST(SamplePassDecision, CombinedEstimateWeighsPassesBySampleCount) {
  // Two equal passes halve the estimate of one.
  EXPECT_DOUBLE_EQ(combinedRelativeError({{0, 16, 0.04}, {16, 32, 0.04}}), 0.02);
  // sum n^2 e / N^2 = (16^2 * 0.04 + 48^2 * 0.01) / 64^2.
  EXPECT_DOUBLE_EQ(combinedRelativeError({{16, 64, 0.01}, {0, 16, 0.04}}),
                   (256 * 0.04 + 2304 * 0.01) / 4096.0);
  // So a tile whose second pass brought it under the target stops there.
  EXPECT_EQ(nextSamplePass({{0, 16, 0.015}, {16, 32, 0.015}}, kTarget), std::nullopt);
  // And one still above it continues after its last sample: 0.025 at 32 predicts 80 samples.
  EXPECT_EQ(nextSamplePass({{0, 16, 0.05}, {16, 32, 0.05}}, kTarget), (SamplePass{32, 128}));
}

TEST(SamplePassDecision, DecisionIsAPureFunctionOfThePassesWhateverTheirOrder) {
  std::vector<PassStatistics> passes{{0, 16, 0.08}, {16, 64, 0.03}, {64, 128, 0.02}};
  const auto expected = nextSamplePass(passes, kTarget);
  ASSERT_TRUE(expected);
  std::sort(passes.begin(), passes.end(), [](const PassStatistics& a, const PassStatistics& b) {
    return a.sampleStart > b.sampleStart;
  });
  EXPECT_EQ(nextSamplePass(passes, kTarget), expected);
  EXPECT_EQ(expected->sampleStart, 128u);
}

TEST(SamplePassDecision, PassesThatDoNotTileTheSequenceAreRefused) {
  EXPECT_THROW(nextSamplePass({}, kTarget), std::invalid_argument);
  EXPECT_THROW(nextSamplePass({{0, 16, 0.1}, {32, 64, 0.1}}, kTarget), std::invalid_argument);
  EXPECT_THROW(nextSamplePass({{0, 16, 0.1}, {8, 32, 0.1}}, kTarget), std::invalid_argument);
  EXPECT_THROW(nextSamplePass({{4, 16, 0.1}}, kTarget), std::invalid_argument);
  EXPECT_THROW(nextSamplePass({{0, 16, -1}}, kTarget), std::invalid_argument);
  EXPECT_THROW(nextSamplePass({{0, 16, std::numeric_limits<double>::quiet_NaN()}}, kTarget),
               std::invalid_argument);
}

TEST(SamplePassDecision, TargetMustBeFiniteAndPositive) {
  for (double bad : {0.0, -0.5, std::numeric_limits<double>::infinity()}) {
    try {
      nextSamplePass({{0, 16, 0.1}}, AdaptiveTarget{bad, 64});
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("target_error"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace tessera::scheduler
