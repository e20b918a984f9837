#pragma once
// Assembles one frame from tiles that arrive in any order (the farm master's job) into a tiled
// OpenEXR file, so no frame-sized buffer is ever held in memory.
//
// Files: tiles go into a partial file next to the final path ("<name>.<pid>-<n>.partial.exr",
// RANDOM_Y line order, so each tile is written the moment it arrives; uncompressed, so it
// takes width x height x channels x 4 bytes of disk until finish()). finish() rewrites it,
// one row of tiles at a time, into a temporary file in INCREASING_Y order and renames that onto
// the final path atomically; abort() (or destruction before finish) removes the partial. A
// partial file never stands at the final path.
//
// Half overflow while tiles stream in: the pixel type must be in the header before the first
// tile, but whether a value exceeds half range is known only after the last. So with half asked
// and no clamping, the partial file stores float and the writer tracks the largest |value|;
// finish() writes half if every value fits and float (with a warning) otherwise: the same rule
// as writeExrFile(). With clampToHalf, tiles are clamped on arrival and the partial is half. The
// rewrite at finish() also makes the final bytes independent of tile arrival order.
//
// Master restart: a partial file is not reopened (OpenEXR cannot append to a closed tiled
// file). After a restart the scheduler re-feeds the finished tiles from its spool into a new
// writer; tiles are rendered once, only re-assembled.
#include <Imath/ImathVec.h>
#include <OpenEXR/ImfForward.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "renderer/image_io/atomic_output_path.h"
#include "renderer/image_io/exr_image.h"
#include "renderer/image_io/exr_write_options.h"
#include "renderer/util/image_buffer.h"

namespace tessera {

struct TiledFrameSpec {
  int width = 0;
  int height = 0;
  int tileSize = 64;  // square tiles; the scheduler's tile grid and the file's are the same
  std::vector<std::string> channels;
  ExrWriteOptions options;
};

class TiledFrameWriter {
 public:
  // Creates the partial file. Throws ImageIoError on an invalid spec or an unwritable directory.
  TiledFrameWriter(std::filesystem::path finalPath, TiledFrameSpec spec);
  ~TiledFrameWriter();
  TiledFrameWriter(const TiledFrameWriter&) = delete;
  TiledFrameWriter& operator=(const TiledFrameWriter&) = delete;

  // Writes the tile whose top-left pixel is `origin`: it must lie on the tile grid, have that
  // grid cell's size (smaller at the right and bottom edges) and exactly the frame's channels
  // in order, and not have been written before. Throws ImageIoError naming what is wrong.
  // Safe to call from several threads.
  void writeTile(const ImageBuffer& tile, Imath::V2i origin);
  // A tile as decodeExr() returns it, placed at its data window's origin.
  void writeTile(const ExrImage& tile) { writeTile(tile.image, tile.origin); }

  bool hasTile(Imath::V2i origin) const;
  int tilesWritten() const;
  int tileCount() const { return tilesX_ * tilesY_; }
  const std::filesystem::path& partialPath() const { return partial_.temporary(); }
  const std::filesystem::path& finalPath() const { return partial_.final(); }

  // With every tile written: writes the final file and renames it into place. Throws
  // ImageIoError when tiles are missing (the partial stays, more tiles may come).
  ExrWriteReport finish();
  // Removes the partial file; the final path is untouched.
  void abort();

  // Removes partial files of `finalPath` left by other processes (a master killed mid-frame);
  // those of this process belong to live writers and stay. Returns how many were removed.
  static int removeStalePartials(const std::filesystem::path& finalPath);

 private:
  int tileIndex(Imath::V2i origin, const ImageBuffer* tile) const;
  void closePartial();

  TiledFrameSpec spec_;
  int tilesX_ = 0, tilesY_ = 0;
  AtomicOutputPath partial_;
  std::unique_ptr<Imf::TiledOutputFile> file_;
  bool partialIsHalf_ = false;
  std::vector<bool> written_;
  int writtenCount_ = 0;
  float maxAbs_ = 0.0f;
  ExrWriteReport report_;
  bool closed_ = false;
  mutable std::mutex mutex_;
};

}  // namespace tessera
