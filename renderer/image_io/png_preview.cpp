#include "renderer/image_io/png_preview.h"

#include <fmt/format.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <vector>

#include "renderer/image_io/atomic_output_path.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

// libpng reports errors by longjmp; nothing with a destructor may live between its setjmp and
// the libpng calls, so the state it touches is plain data and C++ errors become png_error().
struct PngSink {
  std::string* bytes;
  char error[256];
};

void onPngError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  std::snprintf(sink->error, sizeof sink->error, "%s", message);
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

void onPngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    sink->bytes->append(reinterpret_cast<const char*>(data), length);
  } catch (...) {
    failed = true;
  }
  if (failed) png_error(png, "out of memory");
}

void onPngFlush(png_structp) {}

// Returns false with sink->error set when libpng fails.
bool writePngRows(PngSink* sink, const Image8& image, png_bytepp rows, bool srgb, double gamma) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, onPngError, onPngWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, sink, onPngWrite, onPngFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8,
               image.channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (srgb)
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  else
    png_set_gAMA(png, info, 1.0 / gamma);
  png_set_rows(png, info, rows);
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encodePng(const Image8& image, const DisplayMapping& mapping) {
  if (image.width <= 0 || image.height <= 0 || (image.channels != 3 && image.channels != 4) ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels)
    throw ImageIoError(fmt::format("PNG: cannot encode a {}x{} image with {} channels and {} bytes",
                                   image.width, image.height, image.channels, image.pixels.size()));
  if (mapping.transfer == TransferFunction::Gamma && !(mapping.gamma > 0.0f))
    throw ImageIoError(fmt::format("PNG: gamma must be positive, got {}", mapping.gamma));
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  const size_t stride = static_cast<size_t>(image.width) * image.channels;
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.pixels.data() + y * stride);  // libpng only reads
  std::string bytes;
  PngSink sink{&bytes, {}};
  if (!writePngRows(&sink, image, rows.data(), mapping.transfer == TransferFunction::Srgb,
                    mapping.gamma))
    throw ImageIoError(fmt::format("PNG: libpng failed: {}", sink.error));
  return bytes;
}

void writePngPreview(const std::filesystem::path& path, const ImageBuffer& image,
                     const DisplayMapping& mapping, bool withAlpha) {
  const std::string target = path.string();
  validateOutputDirectory(path);
  std::string bytes;
  try {
    bytes = encodePng(quantize(image, mapping, withAlpha), mapping);
  } catch (const ImageIoError& e) {
    throw ImageIoError(fmt::format("{}: {}", target, e.what()));
  }
  AtomicOutputPath output(path, ".tmp.png");
  {
    std::ofstream stream(output.temporary(), std::ios::binary | std::ios::trunc);
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    stream.close();
    if (!stream) throw ImageIoError(fmt::format("{}: writing failed", target));
  }
  output.commit();
}

}  // namespace tessera
