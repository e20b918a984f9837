#include "scheduler/output_pattern.h"

#include <gtest/gtest.h>

namespace tessera::scheduler {
namespace {

TEST(OutputPattern, HashRunBecomesZeroPaddedFrame) {
  EXPECT_EQ(framePath("shot.####.exr", 7, true), "shot.0007.exr");
  EXPECT_EQ(framePath("a/b.##.exr", 123, true), "a/b.123.exr");
  EXPECT_EQ(framePath("shot.####.exr", -3, true), "shot.-0003.exr");
}

TEST(OutputPattern, PlainNameIsKeptForOneFrameAndNumberedForSeveral) {
  EXPECT_EQ(framePath("still.exr", 1, false), "still.exr");
  EXPECT_EQ(framePath("seq.exr", 12, true), "seq.0012.exr");
}

TEST(OutputPattern, PreviewReplacesTheExtension) {
  EXPECT_EQ(previewPath("out/shot.0007.exr"), "out/shot.0007.png");
  EXPECT_EQ(previewPath("dir.v2/noext"), "dir.v2/noext.png");
}

}  // namespace
}  // namespace tessera::scheduler
