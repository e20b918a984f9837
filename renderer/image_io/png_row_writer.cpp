#include "renderer/image_io/png_row_writer.h"

#include <fmt/format.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>

#include "renderer/image_io/image_io_error.h"

namespace tessera {

// libpng reports errors by longjmp; nothing with a destructor may live between a setjmp and the
// libpng calls it guards, so C++ errors in the sink become png_error() and the message is kept
// in plain storage.
struct PngRowWriter::State {
  png_structp png = nullptr;
  png_infop info = nullptr;
  Sink sink;
  char error[256] = {};
};

namespace {

void onPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngRowWriter::State*>(png_get_error_ptr(png));
  std::snprintf(state->error, sizeof state->error, "%s", message);
  png_longjmp(png, 1);
}

void onPngWarning(png_structp, png_const_charp) {}

void onPngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngRowWriter::State*>(png_get_io_ptr(png));
  bool stored = false;
  try {
    stored = state->sink(std::string_view(reinterpret_cast<const char*>(data), length));
  } catch (...) {
  }
  if (!stored) png_error(png, "the output could not be written");
}

void onPngFlush(png_structp) {}

// Each returns false with state->error set when libpng fails.
bool startPng(PngRowWriter::State* state, int width, int height, int channels, bool srgb,
              double gamma) {
  state->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, onPngError, onPngWarning);
  if (!state->png) return false;
  state->info = png_create_info_struct(state->png);
  if (!state->info) return false;
  if (setjmp(png_jmpbuf(state->png))) return false;
  png_set_write_fn(state->png, state, onPngWrite, onPngFlush);
  png_set_IHDR(state->png, state->info, static_cast<png_uint_32>(width),
               static_cast<png_uint_32>(height), 8,
               channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (srgb)
    png_set_sRGB_gAMA_and_cHRM(state->png, state->info, PNG_sRGB_INTENT_PERCEPTUAL);
  else
    png_set_gAMA(state->png, state->info, 1.0 / gamma);
  png_write_info(state->png, state->info);
  return true;
}

bool writePngRow(PngRowWriter::State* state, const uint8_t* row) {
  if (setjmp(png_jmpbuf(state->png))) return false;
  png_write_row(state->png, row);  // libpng only reads the row
  return true;
}

bool endPng(PngRowWriter::State* state) {
  if (setjmp(png_jmpbuf(state->png))) return false;
  png_write_end(state->png, state->info);
  return true;
}

}  // namespace

PngRowWriter::PngRowWriter(int width, int height, int channels, const DisplayMapping& mapping,
                           Sink sink)
    : width_(width), height_(height), channels_(channels), state_(new State) {
  state_->sink = std::move(sink);
  try {
    if (width <= 0 || height <= 0 || (channels != 3 && channels != 4))
      throw ImageIoError(fmt::format("PNG: cannot encode a {}x{} image with {} channels", width,
                                     height, channels));
    if (mapping.transfer == TransferFunction::Gamma && !(mapping.gamma > 0.0f))
      throw ImageIoError(fmt::format("PNG: gamma must be positive, got {}", mapping.gamma));
    if (!startPng(state_, width, height, channels, mapping.transfer == TransferFunction::Srgb,
                  mapping.gamma))
      throw ImageIoError(fmt::format("PNG: libpng failed: {}", state_->error));
  } catch (...) {
    png_destroy_write_struct(&state_->png, state_->info ? &state_->info : nullptr);
    delete state_;
    throw;
  }
}

PngRowWriter::~PngRowWriter() {
  png_destroy_write_struct(&state_->png, state_->info ? &state_->info : nullptr);
  delete state_;
}

void PngRowWriter::writeRow(std::span<const uint8_t> row) {
  if (row.size() != static_cast<size_t>(width_) * channels_ || rowsWritten_ >= height_)
    throw ImageIoError(fmt::format("PNG: row {} of {} has {} bytes, expected {}", rowsWritten_,
                                   height_, row.size(), static_cast<size_t>(width_) * channels_));
  if (!writePngRow(state_, row.data()))
    throw ImageIoError(fmt::format("PNG: libpng failed: {}", state_->error));
  ++rowsWritten_;
}

void PngRowWriter::finish() {
  if (rowsWritten_ != height_)
    throw ImageIoError(
        fmt::format("PNG: {} of {} rows written before the end", rowsWritten_, height_));
  if (!endPng(state_)) throw ImageIoError(fmt::format("PNG: libpng failed: {}", state_->error));
}

}  // namespace tessera
