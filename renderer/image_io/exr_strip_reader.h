#pragma once
// Reads an EXR file (scanline or tiled, first part) a strip of rows at a time, as float, so a
// frame can be processed without holding it whole: memory is the caller's strip plus what
// OpenEXR buffers for one row of tiles (or one block of scanlines).
#include <OpenEXR/ImfForward.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "renderer/image_io/exr_image.h"
#include "renderer/util/image_buffer.h"

namespace tessera {

class ExrStripReader {
 public:
  // Opens `path` and checks its header against `limits` before OpenEXR allocates for it.
  // Throws ImageIoError naming the path (missing, not an EXR, incomplete, over the limits).
  explicit ExrStripReader(const std::filesystem::path& path, const ExrReadLimits& limits = {});
  ~ExrStripReader();
  ExrStripReader(const ExrStripReader&) = delete;
  ExrStripReader& operator=(const ExrStripReader&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // In the writer's order (as readExrFile gives them).
  const std::vector<std::string>& channels() const { return channels_; }

  // Reads `rowCount` rows starting `firstRow` rows below the top of the data window into
  // `strip`, which is reshaped to width() x rowCount when it is not already (its storage is
  // reused). Throws ImageIoError.
  void read(int firstRow, int rowCount, ImageBuffer& strip);

 private:
  std::string source_;
  std::ifstream file_;
  std::unique_ptr<Imf::IStream> stream_;
  std::unique_ptr<Imf::InputFile> exr_;
  int width_ = 0, height_ = 0, minX_ = 0, minY_ = 0;
  std::vector<std::string> channels_;
};

}  // namespace tessera
