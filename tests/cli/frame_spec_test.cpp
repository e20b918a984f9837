// Frame specs as users write them, and refusals that name the part that cannot be read.
#include "node/cli/frame_spec.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tessera::node {
namespace {

using Frames = std::vector<int>;

std::string refusal(const std::string& spec, size_t maxFrames = 100000) {
  try {
    parseFrameSpec(spec, maxFrames);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "accepted";
}

TEST(FrameSpec, RangesStepsListsAndTheirMixture) {
  EXPECT_EQ(parseFrameSpec("7"), Frames({7}));
  EXPECT_EQ(parseFrameSpec("1-5"), Frames({1, 2, 3, 4, 5}));
  EXPECT_EQ(parseFrameSpec("1-100").size(), 100u);
  EXPECT_EQ(parseFrameSpec("1-100x5"),
            Frames({1, 6, 11, 16, 21, 26, 31, 36, 41, 46, 51, 56, 61, 66, 71, 76, 81, 86, 91, 96}));
  EXPECT_EQ(parseFrameSpec("1,5,9"), Frames({1, 5, 9}));
  EXPECT_EQ(parseFrameSpec("1-10,20-30x2"),
            Frames({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 20, 22, 24, 26, 28, 30}));
  EXPECT_EQ(parseFrameSpec(" 3 , 1 "), Frames({3, 1}));  // the order written is the render order
  EXPECT_EQ(parseFrameSpec("-3--1"), Frames({-3, -2, -1}));
  EXPECT_EQ(parseFrameSpec("-2-2x2"), Frames({-2, 0, 2}));
  EXPECT_EQ(parseFrameSpec("4-4"), Frames({4}));
  EXPECT_EQ(parseFrameSpec("1-10x4"), Frames({1, 5, 9}));  // the step need not reach the end
}

TEST(FrameSpec, ABadPartIsNamedWithWhatWasExpected) {
  EXPECT_EQ(refusal("1-10,2O-30"),
            "frame spec part '2O-30': unexpected 'O-30' (expected N, A-B or A-BxS)");
  EXPECT_EQ(refusal("1,5-"), "frame spec part '5-': expected the last frame (N, A-B or A-BxS)");
  EXPECT_EQ(refusal("1-10x0"), "frame spec part '1-10x0': the step must be at least 1");
  EXPECT_EQ(refusal("1-10x-2"), "frame spec part '1-10x-2': the step must be at least 1");
  EXPECT_EQ(refusal("10-1"), "frame spec part '10-1': the last frame 1 is before the first 10");
  EXPECT_EQ(refusal("5x2"), "frame spec part '5x2': unexpected 'x2' (expected N, A-B or A-BxS)");
  EXPECT_EQ(refusal("1-5,3"), "frame spec part '3': frame 3 is already named by '1-5'");
  EXPECT_EQ(refusal("1,,2"), "frame spec '1,,2' has an empty part at character 3");
  EXPECT_EQ(refusal("1,"), "frame spec '1,' has an empty part at character 3");
  EXPECT_EQ(refusal(""), "frame spec is empty (expected e.g. 1-100, 1-100x5 or 1,5,9)");
  EXPECT_EQ(refusal("abc"), "frame spec part 'abc': expected the first frame (N, A-B or A-BxS)");
  EXPECT_EQ(refusal("1-99999999999"),
            "frame spec part '1-99999999999': the last frame is out of range");
  EXPECT_EQ(refusal("1-2000000000"),
            "frame spec part '1-2000000000': the spec names more than 100000 frames");
  EXPECT_EQ(refusal("1-10,11-20", 15),
            "frame spec part '11-20': the spec names more than 15 frames");
  EXPECT_EQ(refusal("1-15", 15), "accepted");
}

TEST(FrameSpec, FormatIsTheShortestSpecOfTheSameFrames) {
  EXPECT_EQ(formatFrameSpec({}), "");
  EXPECT_EQ(formatFrameSpec({4}), "4");
  EXPECT_EQ(formatFrameSpec({1, 2}), "1,2");
  EXPECT_EQ(formatFrameSpec({1, 2, 3, 4}), "1-4");
  EXPECT_EQ(formatFrameSpec({1, 6, 11, 16}), "1-16x5");
  EXPECT_EQ(formatFrameSpec({3, 1}), "3,1");
  for (const std::string spec :
       {"1-100", "1-100x5", "1,5,9", "1-10,20-30x2", "-3--1", "9,1-4", "1-10,12,14"}) {
    const Frames frames = parseFrameSpec(spec);
    EXPECT_EQ(parseFrameSpec(formatFrameSpec(frames)), frames) << spec;
  }
  EXPECT_EQ(formatFrameSpec(parseFrameSpec("1-10,20-30x2")), "1-10,20-30x2");
}

}  // namespace
}  // namespace tessera::node
