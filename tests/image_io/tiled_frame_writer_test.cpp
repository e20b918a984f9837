#include "renderer/image_io/tiled_frame_writer.h"

#include <Imath/half.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/image_io_error.h"
#include "tests/image_io/test_support.h"

namespace tessera {
namespace {

using testing::randomImage;

class TiledFrameWriterTest : public testing::ScratchDir {};

const std::vector<std::string> kChannels = {"R", "G", "B", "A", "Z"};

struct Tile {
  ImageBuffer image;
  Imath::V2i origin;
};

// Cuts `frame` into the tiles of a `size` grid, row by row.
std::vector<Tile> cut(const ImageBuffer& frame, int size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < frame.height; y += size)
    for (int x = 0; x < frame.width; x += size) {
      const int w = std::min(size, frame.width - x), h = std::min(size, frame.height - y);
      Tile tile{ImageBuffer(w, h, frame.channels), {x, y}};
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          for (size_t c = 0; c < frame.channelCount(); ++c)
            tile.image.at(i, j, c) = frame.at(x + i, y + j, c);
      tiles.push_back(std::move(tile));
    }
  return tiles;
}

std::string bytesOf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TiledFrameSpec specFor(const ImageBuffer& frame, int tileSize, ExrWriteOptions options = {}) {
  return TiledFrameSpec{frame.width, frame.height, tileSize, frame.channels, options};
}

TEST_F(TiledFrameWriterTest, ShuffledTilesGiveTheSamePixelsAndTheSameBytes) {
  const ImageBuffer frame = randomImage(100, 70, kChannels, 50.0f);
  std::vector<Tile> tiles = cut(frame, 32);  // 4 x 3 tiles, the last column and row partial
  const ExrWriteOptions asFloat{.pixelType = ExrPixelType::Float};

  const auto inOrder = dir_ / "in_order.exr";
  TiledFrameWriter first(inOrder, specFor(frame, 32, asFloat));
  for (const Tile& t : tiles) first.writeTile(t.image, t.origin);
  first.finish();

  // The second frame takes its tiles as a master does: EXR bytes from workers, decoded.
  std::shuffle(tiles.begin(), tiles.end(), std::mt19937(11));
  const auto shuffled = dir_ / "shuffled.exr";
  TiledFrameWriter second(shuffled, specFor(frame, 32, asFloat));
  for (const Tile& t : tiles)
    second.writeTile(decodeExr(encodeExr(t.image, t.origin, asFloat).bytes));
  second.finish();

  const ExrImage a = readExrFile(inOrder), b = readExrFile(shuffled);
  EXPECT_EQ(a.image.channels, kChannels);
  EXPECT_EQ(a.image.pixels, frame.pixels);
  EXPECT_EQ(b.image.pixels, frame.pixels);
  EXPECT_EQ(bytesOf(inOrder), bytesOf(shuffled));
}

TEST_F(TiledFrameWriterTest, HalfFramesHoldExactlyTheHalfValuesWhateverTheThreads) {
  const ImageBuffer frame = randomImage(96, 64, kChannels, 1000.0f);
  std::vector<Tile> tiles = cut(frame, 16);
  const auto single = dir_ / "single.exr";
  {
    TiledFrameWriter writer(single, specFor(frame, 16));
    for (const Tile& t : tiles) writer.writeTile(t.image, t.origin);
    EXPECT_EQ(writer.finish().pixelType, ExrPixelType::Half);
  }
  const auto threaded = dir_ / "threaded.exr";
  {
    TiledFrameWriter writer(threaded, specFor(frame, 16));
    std::vector<std::thread> threads;
    for (int k = 0; k < 2; ++k)
      threads.emplace_back([&, k] {
        for (size_t i = k; i < tiles.size(); i += 2)
          writer.writeTile(tiles[i].image, tiles[i].origin);
      });
    for (auto& t : threads) t.join();
    writer.finish();
  }
  const ExrImage back = readExrFile(single);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  for (size_t i = 0; i < frame.pixels.size(); ++i)
    ASSERT_EQ(back.image.pixels[i], static_cast<float>(Imath::half(frame.pixels[i])));
  EXPECT_EQ(bytesOf(single), bytesOf(threaded));
}

TEST_F(TiledFrameWriterTest, TheFinalFileIsTiledInIncreasingOrder) {
  const ImageBuffer frame = randomImage(40, 24, kChannels);
  const auto path = dir_ / "tiled.exr";
  TiledFrameWriter writer(path, specFor(frame, 16));
  for (const Tile& t : cut(frame, 16)) writer.writeTile(t.image, t.origin);
  writer.finish();
  Imf::TiledInputFile file(path.c_str());
  EXPECT_EQ(file.tileXSize(), 16u);
  EXPECT_EQ(file.tileYSize(), 16u);
  EXPECT_EQ(file.header().lineOrder(), Imf::INCREASING_Y);
  EXPECT_EQ(file.header().dataWindow(), Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(39, 23)));
  const std::string header = testing::exrheaderOutput(path);
  if (!header.empty()) {  // the openexr tools read it as a half, 16 x 16 tiled file
    EXPECT_NE(header.find("tile size 16 by 16 pixels"), std::string::npos) << header;
    EXPECT_NE(header.find("16-bit floating-point"), std::string::npos) << header;
    EXPECT_NE(header.find("increasing y"), std::string::npos) << header;
  }
}

TEST_F(TiledFrameWriterTest, NothingStandsAtTheFinalPathBeforeFinish) {
  const ImageBuffer frame = randomImage(48, 48, kChannels);
  const auto path = dir_ / "frame.0001.exr";
  TiledFrameWriter writer(path, specFor(frame, 16));
  EXPECT_EQ(writer.partialPath().parent_path(), path.parent_path());
  for (const Tile& t : cut(frame, 16)) {
    writer.writeTile(t.image, t.origin);
    ASSERT_FALSE(std::filesystem::exists(path));
    ASSERT_TRUE(std::filesystem::exists(writer.partialPath()));
  }
  EXPECT_EQ(writer.tilesWritten(), 9);
  EXPECT_FALSE(std::filesystem::exists(path));
  writer.finish();
  EXPECT_EQ(entries(), std::vector<std::string>{"frame.0001.exr"});
}

TEST_F(TiledFrameWriterTest, AbortAndDestructionLeaveNothing) {
  const ImageBuffer frame = randomImage(48, 48, kChannels);
  const std::vector<Tile> tiles = cut(frame, 16);
  {
    TiledFrameWriter writer(dir_ / "aborted.exr", specFor(frame, 16));
    for (size_t i = 0; i < 4; ++i) writer.writeTile(tiles[i].image, tiles[i].origin);
    writer.abort();
    EXPECT_TRUE(entries().empty());
    EXPECT_THROW(writer.writeTile(tiles[5].image, tiles[5].origin), ImageIoError);
    EXPECT_THROW(writer.finish(), ImageIoError);
  }
  {
    TiledFrameWriter writer(dir_ / "dropped.exr", specFor(frame, 16));
    for (const Tile& t : tiles) writer.writeTile(t.image, t.origin);
  }  // destroyed without finish(): a master that gives up on a frame
  EXPECT_TRUE(entries().empty());
}

TEST_F(TiledFrameWriterTest, StalePartialsOfOtherProcessesAreRemoved) {
  const auto path = dir_ / "shot.0007.exr";
  std::ofstream(dir_ / "shot.0007.exr.999999-3.partial.exr") << "left by a killed master";
  std::ofstream(dir_ / "shot.0008.exr.999999-4.partial.exr") << "another frame's";
  std::ofstream(dir_ / "shot.0007.exr") << "a finished frame";
  const ImageBuffer frame = randomImage(16, 16, kChannels);
  TiledFrameWriter live(path, specFor(frame, 16));
  EXPECT_EQ(TiledFrameWriter::removeStalePartials(path), 1);
  EXPECT_TRUE(std::filesystem::exists(live.partialPath()));
  std::vector<std::string> expected = {live.partialPath().filename().string(), "shot.0007.exr",
                                       "shot.0008.exr.999999-4.partial.exr"};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(entries(), expected);
}

TEST_F(TiledFrameWriterTest, HalfOverflowInAnyTileGivesAFloatFrame) {
  ImageBuffer frame = randomImage(32, 32, kChannels);
  frame.at(20, 25, 1) = 2.0e5f;
  const auto path = dir_ / "overflow.exr";
  TiledFrameWriter writer(path, specFor(frame, 16));
  for (const Tile& t : cut(frame, 16)) writer.writeTile(t.image, t.origin);
  const ExrWriteReport report = writer.finish();
  EXPECT_TRUE(report.switchedToFloat);
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Float);
  EXPECT_EQ(back.image.pixels, frame.pixels);
}

TEST_F(TiledFrameWriterTest, ClampModeAndNonFiniteValuesFollowTheFileRule) {
  ImageBuffer frame = randomImage(32, 16, kChannels);
  frame.at(3, 3, 0) = 1.0e9f;
  frame.at(30, 10, 2) = std::numeric_limits<float>::quiet_NaN();
  frame.at(31, 15, 4) = std::numeric_limits<float>::infinity();
  const auto path = dir_ / "clamped.exr";
  TiledFrameWriter writer(path, specFor(frame, 16, {.clampToHalf = true}));
  for (const Tile& t : cut(frame, 16)) writer.writeTile(t.image, t.origin);
  const ExrWriteReport report = writer.finish();
  EXPECT_EQ(report.pixelType, ExrPixelType::Half);
  EXPECT_EQ(report.valuesClamped, 1u);
  EXPECT_EQ(report.nonFiniteReplaced, 2u);
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  EXPECT_EQ(back.image.at(3, 3, 0), 65504.0f);
  EXPECT_EQ(back.image.at(30, 10, 2), 0.0f);
  EXPECT_EQ(back.image.at(31, 15, 4), 0.0f);
}

template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const ImageIoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ImageIoError thrown";
  return "";
}

TEST_F(TiledFrameWriterTest, WrongTilesAreRefusedWithTheReason) {
  const ImageBuffer frame = randomImage(40, 40, kChannels);
  const std::vector<Tile> tiles = cut(frame, 16);  // 3 x 3, edges 8 wide
  const auto path = dir_ / "strict.exr";
  TiledFrameWriter writer(path, specFor(frame, 16));

  EXPECT_NE(errorOf([&] {
              writer.writeTile(tiles[0].image, {8, 0});
            }).find("tile grid"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              writer.writeTile(tiles[0].image, {32, 0});
            }).find("expected 8x16"),
            std::string::npos);
  ImageBuffer wrongChannels = tiles[0].image;
  wrongChannels.channels[4] = "Y";
  EXPECT_NE(errorOf([&] {
              writer.writeTile(wrongChannels, {0, 0});
            }).find("has channels R,G,B,A,Y, expected R,G,B,A,Z"),
            std::string::npos);

  writer.writeTile(tiles[0].image, tiles[0].origin);
  EXPECT_NE(
      errorOf([&] { writer.writeTile(tiles[0].image, tiles[0].origin); }).find("already written"),
      std::string::npos);
  EXPECT_TRUE(writer.hasTile({0, 0}));
  EXPECT_FALSE(writer.hasTile({16, 0}));

  // finish() with tiles missing says which, and the frame can still be completed.
  EXPECT_NE(errorOf([&] { writer.finish(); }).find("8 of 9 tiles are missing (first at (16, 0))"),
            std::string::npos);
  for (size_t i = 1; i < tiles.size(); ++i) writer.writeTile(tiles[i].image, tiles[i].origin);
  writer.finish();
  EXPECT_EQ(readExrFile(path).image.width, 40);
}

TEST_F(TiledFrameWriterTest, InvalidSpecsAreRefused) {
  EXPECT_THROW(TiledFrameWriter(dir_ / "a.exr", {0, 10, 16, kChannels, {}}), ImageIoError);
  EXPECT_THROW(TiledFrameWriter(dir_ / "b.exr", {10, 10, 0, kChannels, {}}), ImageIoError);
  EXPECT_THROW(TiledFrameWriter(dir_ / "c.exr", {10, 10, 16, {}, {}}), ImageIoError);
  EXPECT_THROW(TiledFrameWriter(dir_ / "missing" / "d.exr", {10, 10, 16, kChannels, {}}),
               ImageIoError);
  EXPECT_TRUE(entries().empty());
}

}  // namespace
}  // namespace tessera
