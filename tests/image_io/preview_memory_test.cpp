// The preview of a large frame holds a strip, never the frame: peak heap use is measured with
// the test binary's counting operator new (allocation_counter.h).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/image_io/tiled_frame_writer.h"
#include "tests/image_io/allocation_counter.h"
#include "tests/image_io/test_support.h"

namespace tessera {
namespace {

class PreviewMemoryTest : public testing::ScratchDir {};

TEST_F(PreviewMemoryTest, ALargeFramesPreviewHoldsOneStripNotTheFrame) {
  constexpr int kWidth = 2048, kHeight = 1024, kTile = 64, kStripRows = 16;
  constexpr size_t kChannels = 4;
  const auto exr = dir_ / "large.exr";
  {
    TiledFrameWriter writer(exr, {kWidth, kHeight, kTile, {"R", "G", "B", "A"}, {}});
    ImageBuffer tile(kTile, kTile, {"R", "G", "B", "A"});
    for (int y0 = 0; y0 < kHeight; y0 += kTile)
      for (int x0 = 0; x0 < kWidth; x0 += kTile) {
        for (int y = 0; y < kTile; ++y)
          for (int x = 0; x < kTile; ++x)
            for (size_t c = 0; c < kChannels; ++c)
              tile.at(x, y, c) = float((x0 + x) * (c + 1) + (y0 + y)) / (kWidth + kHeight);
        writer.writeTile(tile, {x0, y0});
      }
    writer.finish();
  }
  const size_t frameBytes = size_t{kWidth} * kHeight * kChannels * sizeof(float);  // 32 MiB
  const size_t stripBytes = size_t{kWidth} * kStripRows * kChannels * sizeof(float);
  // OpenEXR reads a tiled file as scanlines through a buffer of one row of tiles, in the frame
  // buffer's type (float).
  const size_t tileRowBytes = size_t{kWidth} * kTile * kChannels * sizeof(float);

  testing::resetPeakHeapBytes();
  const size_t before = testing::liveHeapBytes();
  const PngPreviewReport report =
      writePngPreviewFromExr(dir_ / "strips.png", exr, {}, false, kStripRows);
  const size_t streamedPeak = testing::peakHeapBytes() - before;
  EXPECT_EQ(report.stripBytes, stripBytes);
  EXPECT_EQ(report.strips, kHeight / kStripRows);
  // The strip, one row of tiles, and at most 1 MiB for rows, tile decompression and OpenEXR's
  // own state: about a tenth of the frame.
  EXPECT_LE(streamedPeak, stripBytes + tileRowBytes + (size_t{1} << 20))
      << "peak " << streamedPeak << " bytes";
  EXPECT_LT(streamedPeak, frameBytes / 8) << "peak " << streamedPeak << " bytes";

  // The counter sees a whole frame when one is held: the frame read whole, then previewed.
  testing::resetPeakHeapBytes();
  const size_t beforeWhole = testing::liveHeapBytes();
  writePngPreview(dir_ / "whole.png", readExrFile(exr).image);
  const size_t wholePeak = testing::peakHeapBytes() - beforeWhole;
  EXPECT_GT(wholePeak, frameBytes) << "peak " << wholePeak << " bytes";

  std::ifstream a(dir_ / "strips.png", std::ios::binary), b(dir_ / "whole.png", std::ios::binary);
  EXPECT_TRUE(std::string(std::istreambuf_iterator<char>(a), {}) ==
              std::string(std::istreambuf_iterator<char>(b), {}));
  std::printf("preview of a %dx%d frame: peak %zu bytes in strips of %d rows, %zu whole\n", kWidth,
              kHeight, streamedPeak, kStripRows, wholePeak);
}

}  // namespace
}  // namespace tessera
