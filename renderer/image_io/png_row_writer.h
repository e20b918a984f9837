#pragma once
// A PNG encoder fed one row at a time (libpng), so no image-sized buffer is needed: 8-bit RGB or
// RGBA, tagged with the transfer function used (an sRGB chunk, or gAMA for a plain gamma) so
// viewers show it right. Deterministic (no time stamp): the bytes depend only on the rows, never
// on how the caller grouped them.
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

#include "renderer/image_io/quantize.h"

namespace tessera {

class PngRowWriter {
 public:
  // Receives the encoded bytes as they are produced; returns false when they cannot be stored.
  using Sink = std::function<bool(std::string_view bytes)>;

  // Writes the PNG header. Throws ImageIoError on a bad size, channel count or gamma.
  PngRowWriter(int width, int height, int channels, const DisplayMapping& mapping, Sink sink);
  ~PngRowWriter();
  PngRowWriter(const PngRowWriter&) = delete;
  PngRowWriter& operator=(const PngRowWriter&) = delete;

  // The next row: width x channels bytes. Throws ImageIoError (libpng or the sink failed).
  void writeRow(std::span<const uint8_t> row);
  // After the last row: writes the end of the file. Throws ImageIoError.
  void finish();

  struct State;  // libpng's structures (defined with the libpng callbacks)

 private:
  int width_, height_, channels_;
  int rowsWritten_ = 0;
  State* state_;  // libpng's structures and the error text (plain data: libpng uses longjmp)
};

}  // namespace tessera
