#include "renderer/image_io/exr_file.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include "renderer/image_io/image_io_error.h"
#include "tests/image_io/test_support.h"

namespace tessera {
namespace {

using testing::exrheaderOutput;
using testing::randomImage;

class ExrFileTest : public testing::ScratchDir {};

const std::vector<std::string> kRgba = {"R", "G", "B", "A"};

bool bitwiseEqual(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST_F(ExrFileTest, FloatRoundTripIsBitExact) {
  const ImageBuffer image = randomImage(37, 23, kRgba, 1e6f);
  const auto path = dir_ / "float.exr";
  const ExrWriteReport report = writeExrFile(path, image, {.pixelType = ExrPixelType::Float});
  EXPECT_EQ(report.pixelType, ExrPixelType::Float);
  EXPECT_EQ(report.nonFiniteReplaced, 0u);

  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Float);
  EXPECT_EQ(back.origin, Imath::V2i(0, 0));
  ASSERT_EQ(back.image.width, 37);
  ASSERT_EQ(back.image.height, 23);
  ASSERT_EQ(back.image.channels, kRgba);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    ASSERT_TRUE(bitwiseEqual(back.image.pixels[i], image.pixels[i])) << "value " << i;
}

TEST_F(ExrFileTest, EveryCompressionRoundTripsExactlyAndIsRecorded) {
  const ImageBuffer image = randomImage(40, 33, kRgba);
  for (auto [compression, imf] : {std::pair{ExrCompression::Zip, Imf::ZIP_COMPRESSION},
                                  std::pair{ExrCompression::Piz, Imf::PIZ_COMPRESSION},
                                  std::pair{ExrCompression::None, Imf::NO_COMPRESSION}}) {
    const auto path = dir_ / (std::string(toString(compression)) + ".exr");
    writeExrFile(path, image, {.pixelType = ExrPixelType::Float, .compression = compression});
    EXPECT_EQ(Imf::InputFile(path.c_str()).header().compression(), imf);
    EXPECT_EQ(readExrFile(path).image.pixels, image.pixels) << toString(compression);
  }
}

TEST_F(ExrFileTest, HalfIsTheDefaultAndRoundTripsWithinHalfPrecision) {
  const ImageBuffer image = randomImage(31, 17, kRgba, 1000.0f);
  const auto path = dir_ / "half.exr";
  EXPECT_EQ(writeExrFile(path, image).pixelType, ExrPixelType::Half);
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const float v = image.pixels[i], r = back.image.pixels[i];
    // Half keeps 11 significant bits: relative error <= 2^-11 for normal values, and an
    // absolute error below half the smallest subnormal step (2^-25) near zero.
    const float bound = std::max(std::fabs(v) * std::ldexp(1.0f, -11), std::ldexp(1.0f, -25));
    ASSERT_LE(std::fabs(r - v), bound) << "value " << i << " = " << v;
    ASSERT_TRUE(bitwiseEqual(r, static_cast<float>(Imath::half(v))));
  }
  const std::string header = exrheaderOutput(path);
  if (!header.empty()) {
    EXPECT_NE(header.find("16-bit floating-point"), std::string::npos) << header;
    EXPECT_EQ(header.find("32-bit floating-point"), std::string::npos) << header;
  }
}

TEST_F(ExrFileTest, ValueBeyondHalfRangeSwitchesTheWholeFileToFloat) {
  ImageBuffer image = randomImage(8, 8, kRgba);
  image.at(3, 4, 0) = 70000.0f;
  image.at(5, 1, 2) = -1.0e7f;
  const auto path = dir_ / "overflow.exr";
  const ExrWriteReport report = writeExrFile(path, image);
  EXPECT_TRUE(report.switchedToFloat);
  EXPECT_EQ(report.pixelType, ExrPixelType::Float);

  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Float);
  EXPECT_EQ(back.image.at(3, 4, 0), 70000.0f);
  EXPECT_EQ(back.image.at(5, 1, 2), -1.0e7f);
  for (float v : back.image.pixels) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(back.image.pixels, image.pixels);  // float: nothing else was rounded

  const std::string header = exrheaderOutput(path);
  if (!header.empty()) {
    EXPECT_NE(header.find("32-bit floating-point"), std::string::npos) << header;
    EXPECT_EQ(header.find("16-bit floating-point"), std::string::npos) << header;
  }
}

TEST_F(ExrFileTest, HalfMaxItselfStaysHalf) {
  ImageBuffer image(2, 1, {"Y"});
  image.pixels = {65504.0f, -65504.0f};
  const auto path = dir_ / "edge.exr";
  EXPECT_FALSE(writeExrFile(path, image).switchedToFloat);
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  EXPECT_EQ(back.image.pixels, image.pixels);
}

TEST_F(ExrFileTest, ClampModeClampsToHalfMaxAndStaysHalf) {
  ImageBuffer image(3, 1, {"Y"});
  image.pixels = {1.0e6f, -70000.0f, 2.5f};
  const auto path = dir_ / "clamped.exr";
  const ExrWriteReport report = writeExrFile(path, image, {.clampToHalf = true});
  EXPECT_FALSE(report.switchedToFloat);
  EXPECT_EQ(report.valuesClamped, 2u);
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.storedType, ExrPixelType::Half);
  EXPECT_EQ(back.image.pixels, (std::vector<float>{65504.0f, -65504.0f, 2.5f}));
}

TEST_F(ExrFileTest, NonFiniteValuesAreWrittenAsZeroAndCounted) {
  ImageBuffer image(4, 1, {"Y"});
  const float inf = std::numeric_limits<float>::infinity();
  image.pixels = {std::numeric_limits<float>::quiet_NaN(), inf, -inf, 0.75f};
  for (ExrPixelType type : {ExrPixelType::Half, ExrPixelType::Float}) {
    const auto path = dir_ / (std::string(toString(type)) + ".exr");
    const ExrWriteReport report = writeExrFile(path, image, {.pixelType = type});
    EXPECT_EQ(report.nonFiniteReplaced, 3u);
    EXPECT_FALSE(report.switchedToFloat);  // an Inf is not a value "beyond half range"
    EXPECT_EQ(readExrFile(path).image.pixels, (std::vector<float>{0.0f, 0.0f, 0.0f, 0.75f}));
  }
}

TEST_F(ExrFileTest, LayersKeepTheirNamesAndOrder) {
  const std::vector<std::string> channels = {"R",        "G",        "B",        "A",
                                             "Z",        "N.X",      "N.Y",      "N.Z",
                                             "albedo.R", "albedo.G", "albedo.B", "samples.Y"};
  const ImageBuffer image = randomImage(9, 5, channels);
  const auto path = dir_ / "layers.exr";
  writeExrFile(path, image, {.pixelType = ExrPixelType::Float});
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.image.channels, channels);
  EXPECT_EQ(back.image.pixels, image.pixels);

  // The file itself lists exactly these channels (OpenEXR sorts them by name).
  const Imf::InputFile file(path.c_str());
  std::vector<std::string> inFile;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    inFile.emplace_back(it.name());
  std::vector<std::string> sorted = channels;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(inFile, sorted);
}

TEST_F(ExrFileTest, FileFromAnotherWriterReadsRgbaFirst) {
  // Written with OpenEXR directly: no recorded channel order, and a data window off the origin.
  const auto path = dir_ / "foreign.exr";
  const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(9, 9));
  const Imath::Box2i data(Imath::V2i(2, 3), Imath::V2i(4, 4));
  Imf::Header header(display, data);
  std::vector<float> z(6), r(6);
  for (int i = 0; i < 6; ++i) z[i] = 10.0f + i, r[i] = 0.5f * i;
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  header.channels().insert("R", Imf::Channel(Imf::FLOAT));
  {
    Imf::OutputFile out(path.c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice::Make(Imf::FLOAT, z.data(), data));
    fb.insert("R", Imf::Slice::Make(Imf::FLOAT, r.data(), data));
    out.setFrameBuffer(fb);
    out.writePixels(2);
  }
  const ExrImage back = readExrFile(path);
  EXPECT_EQ(back.image.channels, (std::vector<std::string>{"R", "Z"}));
  EXPECT_EQ(back.origin, Imath::V2i(2, 3));
  EXPECT_EQ(back.displayWindow, display);
  ASSERT_EQ(back.image.width, 3);
  ASSERT_EQ(back.image.height, 2);
  EXPECT_EQ(back.image.at(1, 1, 0), r[4]);
  EXPECT_EQ(back.image.at(1, 1, 1), z[4]);
}

TEST_F(ExrFileTest, ReplacingAFileLeavesNoTemporaryBehind) {
  const auto path = dir_ / "frame.exr";
  writeExrFile(path, randomImage(4, 4, kRgba, 1.0f, 1));
  const ImageBuffer second = randomImage(4, 4, kRgba, 1.0f, 2);
  writeExrFile(path, second, {.pixelType = ExrPixelType::Float});
  EXPECT_EQ(entries(), std::vector<std::string>{"frame.exr"});
  EXPECT_EQ(readExrFile(path).image.pixels, second.pixels);
}

TEST_F(ExrFileTest, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const auto path = dir_ / "frame.exr";
  const ImageBuffer good = randomImage(4, 4, kRgba, 1.0f, 1);
  writeExrFile(path, good, {.pixelType = ExrPixelType::Float});
  ImageBuffer bad = good;
  bad.pixels.pop_back();
  EXPECT_THROW(writeExrFile(path, bad), ImageIoError);
  EXPECT_EQ(entries(), std::vector<std::string>{"frame.exr"});
  EXPECT_EQ(readExrFile(path).image.pixels, good.pixels);
}

// Returns the message of the ImageIoError `f` throws, or fails.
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

TEST_F(ExrFileTest, BadInputGivesErrorsThatNameTheProblem) {
  const auto missing = dir_ / "missing.exr";
  std::string message = errorOf([&] { readExrFile(missing); });
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;

  const auto text = dir_ / "text.exr";
  std::ofstream(text) << "this is not an EXR file\n";
  message = errorOf([&] { readExrFile(text); });
  EXPECT_NE(message.find(text.string()), std::string::npos) << message;
  EXPECT_NE(message.find("not an OpenEXR image"), std::string::npos) << message;

  const auto truncated = dir_ / "truncated.exr";
  writeExrFile(truncated, randomImage(32, 32, kRgba));
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
  message = errorOf([&] { readExrFile(truncated); });
  EXPECT_NE(message.find(truncated.string()), std::string::npos) << message;

  const auto noDir = dir_ / "no" / "such" / "dir" / "out.exr";
  message = errorOf([&] { writeExrFile(noDir, randomImage(2, 2, kRgba)); });
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;

  ImageBuffer twice(2, 2, {"R", "R"});
  message = errorOf([&] { writeExrFile(dir_ / "twice.exr", twice); });
  EXPECT_NE(message.find("channel 'R' appears twice"), std::string::npos) << message;

  ImageBuffer empty;
  message = errorOf([&] { writeExrFile(dir_ / "empty.exr", empty); });
  EXPECT_NE(message.find("must be positive"), std::string::npos) << message;
  EXPECT_EQ(entries(), (std::vector<std::string>{"text.exr", "truncated.exr"}));
}

}  // namespace
}  // namespace tessera
