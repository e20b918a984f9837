#include "renderer/image_io/exr_strip_reader.h"

#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "renderer/image_io/exr_header_check.h"
#include "renderer/image_io/exr_layout.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {

ExrStripReader::ExrStripReader(const std::filesystem::path& path, const ExrReadLimits& limits)
    : source_(path.string()) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw ImageIoError(fmt::format("{}: no such file", source_));
  const uint64_t size = std::filesystem::file_size(path, error);
  file_.open(path, std::ios::binary);
  if (!file_) throw ImageIoError(fmt::format("{}: cannot open: {}", source_, std::strerror(errno)));
  try {
    stream_ = std::make_unique<Imf::StdIFStream>(file_, path.c_str());
    checkExrHeader(readExrHeader(*stream_, size, source_), source_, limits);
    exr_ = std::make_unique<Imf::InputFile>(*stream_);
    const Imf::Header& header = exr_->header();
    checkExrHeader(header, source_, limits);
    if (!exr_->isComplete())
      throw ImageIoError(fmt::format("{}: image is incomplete (scanlines are missing)", source_));
    const Imath::Box2i window = header.dataWindow();
    minX_ = window.min.x;
    minY_ = window.min.y;
    width_ = window.max.x - window.min.x + 1;
    height_ = window.max.y - window.min.y + 1;
    channels_ = channelOrder(header);
  } catch (const ImageIoError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: not a readable OpenEXR image: {}", source_, e.what()));
  }
}

ExrStripReader::~ExrStripReader() = default;

void ExrStripReader::read(int firstRow, int rowCount, ImageBuffer& strip) {
  if (firstRow < 0 || rowCount <= 0 || firstRow > height_ - rowCount)
    throw ImageIoError(fmt::format("{}: rows {} to {} are outside the image's {} rows", source_,
                                   firstRow, firstRow + rowCount - 1, height_));
  if (strip.width != width_ || strip.height != rowCount || strip.channels != channels_) {
    strip.width = width_;
    strip.height = rowCount;
    strip.channels = channels_;
    strip.pixels.resize(static_cast<size_t>(width_) * rowCount * channels_.size());
  }
  const Imath::Box2i window(Imath::V2i(minX_, minY_ + firstRow),
                            Imath::V2i(minX_ + width_ - 1, minY_ + firstRow + rowCount - 1));
  try {
    exr_->setFrameBuffer(interleavedFrameBuffer(channels_, strip.pixels.data(), window));
    exr_->readPixels(window.min.y, window.max.y);
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: cannot read rows {} to {}: {}", source_, firstRow,
                                   firstRow + rowCount - 1, e.what()));
  }
}

}  // namespace tessera
