#include "renderer/image_io/png_preview.h"

#include <gtest/gtest.h>
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <fstream>
#include <iterator>

#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/image_io_error.h"
#include "renderer/image_io/tiled_frame_writer.h"
#include "tests/image_io/test_support.h"

namespace tessera {
namespace {

class PngPreviewTest : public testing::ScratchDir {};

// What libpng reads back from PNG bytes, without any transformation.
struct DecodedPng {
  bool ok = false;
  png_uint_32 width = 0, height = 0;
  int colorType = -1, bitDepth = 0;
  bool hasSrgb = false;
  double gamma = 0.0;
  std::vector<uint8_t> pixels;
};

struct ByteSource {
  const std::string* bytes;
  size_t at;
};

void readBytes(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<ByteSource*>(png_get_io_ptr(png));
  if (source->at + length > source->bytes->size()) png_error(png, "truncated");
  std::memcpy(out, source->bytes->data() + source->at, length);
  source->at += length;
}

bool readPngInto(const std::string* bytes, DecodedPng* out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ByteSource source{bytes, 0};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &source, readBytes);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->colorType = png_get_color_type(png, info);
  out->bitDepth = png_get_bit_depth(png, info);
  int intent;
  out->hasSrgb = png_get_sRGB(png, info, &intent) != 0;
  png_get_gAMA(png, info, &out->gamma);
  const size_t rowBytes = png_get_rowbytes(png, info);
  png_bytepp rows = png_get_rows(png, info);
  out->pixels.resize(rowBytes * out->height);
  for (png_uint_32 y = 0; y < out->height; ++y)
    std::memcpy(out->pixels.data() + y * rowBytes, rows[y], rowBytes);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

DecodedPng decodePng(const std::string& bytes) {
  DecodedPng decoded;
  decoded.ok = readPngInto(&bytes, &decoded);
  return decoded;
}

ImageBuffer gradient(int width, int height) {
  ImageBuffer image(width, height, {"R", "G", "B", "A"});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      image.at(x, y, 0) = float(x) / width;
      image.at(x, y, 1) = float(y) / height;
      image.at(x, y, 2) = 0.3f;
      image.at(x, y, 3) = 1.0f;
    }
  return image;
}

TEST_F(PngPreviewTest, PreviewFileIsReadableWithTheRightSizeAndPixels) {
  const ImageBuffer image = gradient(37, 23);
  const auto path = dir_ / "preview.png";
  writePngPreview(path, image);
  std::ifstream in(path, std::ios::binary);
  const DecodedPng png = decodePng(std::string(std::istreambuf_iterator<char>(in), {}));
  ASSERT_TRUE(png.ok);
  EXPECT_EQ(png.width, 37u);
  EXPECT_EQ(png.height, 23u);
  EXPECT_EQ(png.colorType, PNG_COLOR_TYPE_RGB);
  EXPECT_EQ(png.bitDepth, 8);
  EXPECT_TRUE(png.hasSrgb);
  EXPECT_EQ(png.pixels, quantize(image, {}).pixels);
  EXPECT_EQ(entries(), std::vector<std::string>{"preview.png"});
}

TEST_F(PngPreviewTest, RgbaPreviewKeepsAlpha) {
  ImageBuffer image = gradient(16, 8);
  image.at(3, 2, 3) = 0.0f;
  const auto path = dir_ / "alpha.png";
  writePngPreview(path, image, {.dither = Dither::Ordered}, true);
  std::ifstream in(path, std::ios::binary);
  const DecodedPng png = decodePng(std::string(std::istreambuf_iterator<char>(in), {}));
  ASSERT_TRUE(png.ok);
  EXPECT_EQ(png.colorType, PNG_COLOR_TYPE_RGB_ALPHA);
  EXPECT_EQ(png.pixels, quantize(image, {.dither = Dither::Ordered}, true).pixels);
  EXPECT_EQ(png.pixels[(2 * 16 + 3) * 4 + 3], 0);
  EXPECT_EQ(png.pixels[3], 255);
}

TEST_F(PngPreviewTest, PlainGammaIsTaggedWithGama) {
  const DisplayMapping gamma{.transfer = TransferFunction::Gamma, .gamma = 1.8f};
  const DecodedPng png = decodePng(encodePng(quantize(gradient(8, 8), gamma), gamma));
  ASSERT_TRUE(png.ok);
  EXPECT_FALSE(png.hasSrgb);
  EXPECT_NEAR(png.gamma, 1.0 / 1.8, 1e-4);
}

TEST_F(PngPreviewTest, EncodingIsDeterministic) {
  const Image8 image = quantize(gradient(20, 20), {});
  EXPECT_EQ(encodePng(image, {}), encodePng(image, {}));
}

TEST_F(PngPreviewTest, BadInputIsRefusedWithTheReason) {
  Image8 broken{4, 4, 3, std::vector<uint8_t>(10)};
  EXPECT_THROW(encodePng(broken, {}), ImageIoError);
  const Image8 fine = quantize(gradient(4, 4), {});
  EXPECT_THROW(encodePng(fine, {.transfer = TransferFunction::Gamma, .gamma = 0.0f}), ImageIoError);
  try {
    writePngPreview(dir_ / "nowhere" / "p.png", gradient(4, 4));
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  try {
    writePngPreview(dir_ / "depth.png", ImageBuffer(2, 2, {"Z"}));
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("depth.png"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries().empty());
}

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A frame as the master assembles it: a tiled EXR written tile by tile. Smooth ramps with a
// little noise, so error diffusion carries error across every row (and every strip boundary).
std::filesystem::path tiledFrame(const std::filesystem::path& path, int width, int height,
                                 int tileSize) {
  TiledFrameSpec spec{width, height, tileSize, {"R", "G", "B", "A"}, {}};
  TiledFrameWriter writer(path, spec);
  const ImageBuffer noise = testing::randomImage(tileSize, tileSize, {"N"}, 0.01f);
  for (int y0 = 0; y0 < height; y0 += tileSize)
    for (int x0 = 0; x0 < width; x0 += tileSize) {
      ImageBuffer tile(std::min(tileSize, width - x0), std::min(tileSize, height - y0),
                       spec.channels);
      for (int y = 0; y < tile.height; ++y)
        for (int x = 0; x < tile.width; ++x) {
          const float n = noise.at(x, y, 0);
          tile.at(x, y, 0) = float(x0 + x) / width + n;
          tile.at(x, y, 1) = float(y0 + y) / height - n;
          tile.at(x, y, 2) = 0.25f + 0.5f * float((x0 + x) * (y0 + y)) / (width * height);
          tile.at(x, y, 3) = (x0 + x + y0 + y) % 13 == 0 ? 0.5f : 1.0f;
        }
      writer.writeTile(tile, {x0, y0});
    }
  writer.finish();
  return path;
}

TEST_F(PngPreviewTest, PreviewFromTheExrIsByteIdenticalWhateverTheStripHeight) {
  const auto exr = tiledFrame(dir_ / "frame.exr", 203, 157, 32);
  const ImageBuffer whole = readExrFile(exr).image;
  for (const Dither dither : {Dither::FloydSteinberg, Dither::Ordered, Dither::None})
    for (const bool withAlpha : {false, true}) {
      const DisplayMapping mapping{.dither = dither};
      writePngPreview(dir_ / "reference.png", whole, mapping, withAlpha);
      const std::string reference = fileBytes(dir_ / "reference.png");
      ASSERT_TRUE(decodePng(reference).ok);
      for (const int stripRows : {1, 2, 7, 32, 33, 64, 156, 157, 1000}) {
        SCOPED_TRACE(::testing::Message() << "dither " << static_cast<int>(dither) << ", alpha "
                                          << withAlpha << ", strips of " << stripRows);
        const auto report =
            writePngPreviewFromExr(dir_ / "strips.png", exr, mapping, withAlpha, stripRows);
        EXPECT_EQ(report.strips, (157 + stripRows - 1) / stripRows);
        EXPECT_TRUE(fileBytes(dir_ / "strips.png") == reference);  // no dump of PNG bytes
      }
    }
  EXPECT_EQ(entries(), (std::vector<std::string>{"frame.exr", "reference.png", "strips.png"}));
}

TEST_F(PngPreviewTest, PreviewFromTheExrIsRefusedWithTheReason) {
  try {
    writePngPreviewFromExr(dir_ / "p.png", dir_ / "missing.exr");
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.exr: no such file"), std::string::npos)
        << e.what();
  }
  const auto exr = dir_ / "depth.exr";
  writeExrFile(exr, ImageBuffer(3, 2, {"Z"}));
  try {
    writePngPreviewFromExr(dir_ / "p.png", exr);
    FAIL() << "no error";
  } catch (const ImageIoError& e) {
    EXPECT_NE(std::string(e.what()).find("needs R, G, B or Y"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writePngPreviewFromExr(dir_ / "p.png", exr, {}, false, 0), ImageIoError);
  EXPECT_EQ(entries(), std::vector<std::string>{"depth.exr"});
}

}  // namespace
}  // namespace tessera
