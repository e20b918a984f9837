#include "scheduler/tile_intake.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera::scheduler {

void validateTile(const Task& task, const JobRecord& job, std::string_view exrBytes) {
  ExrImage tile;
  try {
    tile = decodeExr(exrBytes);
  } catch (const ImageIoError& error) {
    throw TileRejected(
        fmt::format("tile of task {} is not a valid EXR: {}", task.id, error.what()));
  }
  if (tile.image.width != task.width() || tile.image.height != task.height())
    throw TileRejected(fmt::format("tile of task {} is {}x{} pixels, expected {}x{}", task.id,
                                   tile.image.width, tile.image.height, task.width(),
                                   task.height()));
  if (tile.origin.x != task.x0 || tile.origin.y != task.y0)
    throw TileRejected(fmt::format("tile of task {} starts at ({}, {}), expected ({}, {})", task.id,
                                   tile.origin.x, tile.origin.y, task.x0, task.y0));
  if (tile.image.channels != job.channels)
    throw TileRejected(fmt::format("tile of task {} has channels [{}], expected [{}]", task.id,
                                   fmt::join(tile.image.channels, ", "),
                                   fmt::join(job.channels, ", ")));
  const auto& output = job.spec.scene().render().output();
  const bool wantFloat = output.pixel_type() == v1::PIXEL_FLOAT;
  // Half may legitimately become float when a value does not fit, unless clamping was asked.
  const bool typeOk = wantFloat
                          ? tile.storedType == ExrPixelType::Float
                          : (tile.storedType == ExrPixelType::Half || !output.clamp_to_half());
  if (!typeOk)
    throw TileRejected(fmt::format("tile of task {} stores {} pixels, expected {}", task.id,
                                   toString(tile.storedType), wantFloat ? "float" : "half"));
}

void TileIntake::accept(const std::string& leaseId, std::string_view exrBytes) {
  const Task task = scheduler_.checkLease(leaseId);
  if (task.kind != TaskKind::Tile)
    throw TileRejected(fmt::format("task {} is not a tile task", task.id));
  try {
    validateTile(task, scheduler_.job(task.jobId), exrBytes);
  } catch (const TileRejected& rejected) {
    scheduler_.fail(leaseId, rejected.what());
    throw;
  }
  // Durable and verified first (SpoolWriteError leaves the lease as it was, so the worker may
  // send again); then published and marked done in one step under the still valid lease. A
  // refusal in between removes the staged file. A crash between publishing and the store's
  // commit costs one re-render of this tile.
  TileSpool::Staged staged = spool_.stage(task.jobId, task.id, exrBytes);
  scheduler_.complete(leaseId, [&] { staged.publish(); });
}

}  // namespace tessera::scheduler
