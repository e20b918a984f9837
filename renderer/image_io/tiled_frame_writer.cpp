#include "renderer/image_io/tiled_frame_writer.h"

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfTileDescriptionAttribute.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>

#include "renderer/image_io/exr_layout.h"
#include "renderer/image_io/half_range.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

// The partial file lives only until finish(), which recompresses everything anyway: compressing
// it too tripled the cost of assembling a frame (docs/PERFORMANCE.md), for a file read once.
const ExrCompression kPartialCompression = ExrCompression::None;

Imath::Box2i frameWindow(const TiledFrameSpec& spec) {
  return Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(spec.width - 1, spec.height - 1));
}

Imf::Header tiledHeader(const TiledFrameSpec& spec, ExrPixelType type, ExrCompression compression,
                        Imf::LineOrder order) {
  Imf::Header header =
      makeExrHeader(frameWindow(spec), frameWindow(spec), spec.channels, type, compression);
  header.lineOrder() = order;
  header.setTileDescription(Imf::TileDescription(spec.tileSize, spec.tileSize, Imf::ONE_LEVEL));
  return header;
}

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ","));
}

}  // namespace

TiledFrameWriter::TiledFrameWriter(std::filesystem::path finalPath, TiledFrameSpec spec)
    : spec_(std::move(spec)), partial_(finalPath, ".partial.exr") {
  const std::string target = partial_.final().string();
  if (spec_.width <= 0 || spec_.height <= 0 || spec_.tileSize <= 0)
    throw ImageIoError(fmt::format("{}: frame {}x{} with tile size {} must be positive", target,
                                   spec_.width, spec_.height, spec_.tileSize));
  validateForExr(ImageBuffer(1, 1, spec_.channels), target);
  validateOutputDirectory(partial_.final());
  tilesX_ = (spec_.width + spec_.tileSize - 1) / spec_.tileSize;
  tilesY_ = (spec_.height + spec_.tileSize - 1) / spec_.tileSize;
  written_.assign(static_cast<size_t>(tilesX_) * tilesY_, false);
  partialIsHalf_ = spec_.options.pixelType == ExrPixelType::Half && spec_.options.clampToHalf;
  try {
    file_ = std::make_unique<Imf::TiledOutputFile>(
        partial_.temporary().c_str(),
        tiledHeader(spec_, partialIsHalf_ ? ExrPixelType::Half : ExrPixelType::Float,
                    kPartialCompression, Imf::RANDOM_Y));
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: cannot create partial file: {}", target, e.what()));
  }
}

TiledFrameWriter::~TiledFrameWriter() {
  std::lock_guard lock(mutex_);
  if (!closed_) {
    file_.reset();
    partial_.discard();
  }
}

int TiledFrameWriter::tileIndex(Imath::V2i origin, const ImageBuffer* tile) const {
  const std::string target = partial_.final().string();
  const int size = spec_.tileSize;
  if (origin.x < 0 || origin.y < 0 || origin.x >= spec_.width || origin.y >= spec_.height ||
      origin.x % size != 0 || origin.y % size != 0)
    throw ImageIoError(
        fmt::format("{}: tile origin ({}, {}) is not on the {}-pixel tile grid of "
                    "the {}x{} frame",
                    target, origin.x, origin.y, size, spec_.width, spec_.height));
  if (tile) {
    const int width = std::min(size, spec_.width - origin.x);
    const int height = std::min(size, spec_.height - origin.y);
    if (tile->width != width || tile->height != height)
      throw ImageIoError(fmt::format("{}: tile at ({}, {}) is {}x{}, expected {}x{}", target,
                                     origin.x, origin.y, tile->width, tile->height, width, height));
    if (tile->channels != spec_.channels)
      throw ImageIoError(fmt::format("{}: tile at ({}, {}) has channels {}, expected {}", target,
                                     origin.x, origin.y, joined(tile->channels),
                                     joined(spec_.channels)));
    validateForExr(*tile, target);
  }
  return (origin.y / size) * tilesX_ + origin.x / size;
}

void TiledFrameWriter::writeTile(const ImageBuffer& tile, Imath::V2i origin) {
  std::lock_guard lock(mutex_);
  const std::string target = partial_.final().string();
  if (closed_) throw ImageIoError(fmt::format("{}: frame is already finished or aborted", target));
  const int index = tileIndex(origin, &tile);
  if (written_[index])
    throw ImageIoError(
        fmt::format("{}: tile at ({}, {}) was already written", target, origin.x, origin.y));

  std::vector<float> values = tile.pixels;
  report_.nonFiniteReplaced += replaceNonFinite(values);
  if (partialIsHalf_) report_.valuesClamped += clampToHalfRange(values);
  maxAbs_ = std::max(maxAbs_, maxAbsValue(values));
  const Imath::Box2i window(origin, origin + Imath::V2i(tile.width - 1, tile.height - 1));
  try {
    std::vector<Imath::half> halves;
    if (partialIsHalf_) {
      halves = toHalf(values);
      file_->setFrameBuffer(
          interleavedFrameBuffer(spec_.channels, Imf::HALF, halves.data(), window));
    } else {
      file_->setFrameBuffer(interleavedFrameBuffer(spec_.channels, values.data(), window));
    }
    file_->writeTile(origin.x / spec_.tileSize, origin.y / spec_.tileSize);
  } catch (const std::exception& e) {
    throw ImageIoError(
        fmt::format("{}: cannot write tile at ({}, {}): {}", target, origin.x, origin.y, e.what()));
  }
  written_[index] = true;
  ++writtenCount_;
}

bool TiledFrameWriter::hasTile(Imath::V2i origin) const {
  std::lock_guard lock(mutex_);
  return written_[tileIndex(origin, nullptr)];
}

int TiledFrameWriter::tilesWritten() const {
  std::lock_guard lock(mutex_);
  return writtenCount_;
}

void TiledFrameWriter::closePartial() {
  file_.reset();
  partial_.discard();
  closed_ = true;
}

ExrWriteReport TiledFrameWriter::finish() {
  std::lock_guard lock(mutex_);
  const std::string target = partial_.final().string();
  if (closed_) throw ImageIoError(fmt::format("{}: frame is already finished or aborted", target));
  if (writtenCount_ != tileCount()) {
    const auto missing = std::find(written_.begin(), written_.end(), false) - written_.begin();
    throw ImageIoError(fmt::format(
        "{}: {} of {} tiles are missing (first at ({}, {}))", target, tileCount() - writtenCount_,
        tileCount(), (missing % tilesX_) * spec_.tileSize, (missing / tilesX_) * spec_.tileSize));
  }

  ExrWriteReport report = report_;
  report.pixelType = spec_.options.pixelType;
  if (report.nonFiniteReplaced > 0)
    spdlog::warn("{}: {} non-finite values written as 0", target, report.nonFiniteReplaced);
  if (report.valuesClamped > 0)
    spdlog::warn("{}: {} values beyond half range clamped to +-65504", target,
                 report.valuesClamped);
  if (report.pixelType == ExrPixelType::Half && maxAbs_ > kHalfMax) {
    spdlog::warn("{}: value {} is beyond half range (65504); writing float pixels", target,
                 maxAbs_);
    report.pixelType = ExrPixelType::Float;
    report.switchedToFloat = true;
  }

  try {
    file_.reset();  // completes the partial file's offset table
    AtomicOutputPath output(partial_.final(), ".tmp.exr");
    {
      Imf::TiledInputFile in(partial_.temporary().c_str());
      Imf::TiledOutputFile out(
          output.temporary().c_str(),
          tiledHeader(spec_, report.pixelType, spec_.options.compression, Imf::INCREASING_Y));
      // One row of tiles at a time keeps memory at width x tileSize pixels.
      std::vector<float> row;
      std::vector<Imath::half> halves;
      for (int ty = 0; ty < tilesY_; ++ty) {
        const int y0 = ty * spec_.tileSize;
        const int y1 = std::min(spec_.height, y0 + spec_.tileSize) - 1;
        const Imath::Box2i window(Imath::V2i(0, y0), Imath::V2i(spec_.width - 1, y1));
        row.assign(static_cast<size_t>(spec_.width) * (y1 - y0 + 1) * spec_.channels.size(), 0);
        in.setFrameBuffer(interleavedFrameBuffer(spec_.channels, row.data(), window));
        in.readTiles(0, tilesX_ - 1, ty, ty);
        if (report.pixelType == ExrPixelType::Half) {
          halves = toHalf(row);
          out.setFrameBuffer(
              interleavedFrameBuffer(spec_.channels, Imf::HALF, halves.data(), window));
        } else {
          out.setFrameBuffer(interleavedFrameBuffer(spec_.channels, row.data(), window));
        }
        out.writeTiles(0, tilesX_ - 1, ty, ty);
      }
    }
    output.commit();
  } catch (const std::exception& e) {
    closePartial();
    throw ImageIoError(fmt::format("{}: cannot finish frame: {}", target, e.what()));
  }
  closePartial();
  return report;
}

void TiledFrameWriter::abort() {
  std::lock_guard lock(mutex_);
  if (!closed_) closePartial();
}

int TiledFrameWriter::removeStalePartials(const std::filesystem::path& finalPath) {
  // Partial names are "<name>.<pid>-<n>.partial.exr" (atomic_output_path.h).
  const std::string prefix = finalPath.filename().string() + ".";
  const std::string suffix = ".partial.exr";
  const std::string ours = prefix + std::to_string(::getpid()) + "-";
  const std::filesystem::path directory =
      finalPath.parent_path().empty() ? std::filesystem::path(".") : finalPath.parent_path();
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > prefix.size() + suffix.size() && name.starts_with(prefix) &&
        name.ends_with(suffix) && !name.starts_with(ours) &&
        std::filesystem::remove(entry.path(), error))
      ++removed;
  }
  return removed;
}

}  // namespace tessera
