#include "scheduler/tile_intake.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <optional>

#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera::scheduler {

ExrTileExpectation tileExpectation(const Task& task, const JobRecord& job) {
  ExrTileExpectation expected;
  expected.dataWindow =
      Imath::Box2i(Imath::V2i(task.x0, task.y0),
                   Imath::V2i(task.x0 + task.width() - 1, task.y0 + task.height() - 1));
  expected.channels = job.channels;
  switch (job.spec.compression()) {
    case v1::TILE_COMPRESSION_PIZ:
      expected.compression = ExrCompression::Piz;
      break;
    case v1::TILE_COMPRESSION_NONE:
      expected.compression = ExrCompression::None;
      break;
    default:
      expected.compression = ExrCompression::Zip;
      break;
  }
  const auto& output = job.spec.scene().render().output();
  // Half may legitimately become float when a value does not fit, unless clamping was asked.
  // Sample passes are merged on the master, so they travel as float whatever the frame's type.
  const bool wantFloat = output.pixel_type() == v1::PIXEL_FLOAT || job.spec.has_adaptive();
  expected.halfAllowed = !wantFloat;
  expected.floatAllowed = wantFloat || !output.clamp_to_half();
  return expected;
}

void validateTile(const Task& task, const JobRecord& job, std::string_view exrBytes) {
  // The header is checked against the task before anything is decoded, so a small hostile
  // header cannot make the master allocate for a large image.
  ExrImage tile;
  try {
    tile = decodeExrTile(exrBytes, tileExpectation(task, job));
  } catch (const ImageIoError& error) {
    throw TileRejected(fmt::format("tile of task {} is refused: {}", task.id, error.what()));
  }
  // The header matched as a set; the writer's order must be the job's too.
  if (tile.image.channels != job.channels)
    throw TileRejected(fmt::format("tile of task {} has channels [{}], expected [{}]", task.id,
                                   fmt::join(tile.image.channels, ", "),
                                   fmt::join(job.channels, ", ")));
}

double checkedRelativeError(const Task& task, const v1::TileStatistics* statistics) {
  if (!statistics)
    throw TileRejected(
        fmt::format("tile of task {} is refused: statistics: required for a sample pass", task.id));
  if (statistics->sample_start() != task.sampleStart || statistics->sample_end() != task.sampleEnd)
    throw TileRejected(fmt::format(
        "tile of task {} is refused: statistics.sample_start/sample_end: [{}, {}) rendered, the "
        "task is samples [{}, {})",
        task.id, statistics->sample_start(), statistics->sample_end(), task.sampleStart,
        task.sampleEnd));
  if (!std::isfinite(statistics->relative_error()) || statistics->relative_error() < 0)
    throw TileRejected(fmt::format(
        "tile of task {} is refused: statistics.relative_error: {} is not a finite value >= 0",
        task.id, statistics->relative_error()));
  const uint64_t most =
      static_cast<uint64_t>(task.width()) * task.height() * (task.sampleEnd - task.sampleStart);
  if (statistics->samples() > most)
    throw TileRejected(
        fmt::format("tile of task {} is refused: statistics.samples: {}, the pass has at most {}",
                    task.id, statistics->samples(), most));
  return statistics->relative_error();
}

void TileIntake::accept(const std::string& leaseId, std::string_view exrBytes,
                        const v1::TileStatistics* statistics) {
  const Task task = scheduler_.checkLease(leaseId);
  if (task.kind != TaskKind::Tile)
    throw TileRejected(fmt::format("task {} is not a tile task", task.id));
  std::optional<double> relativeError;
  try {
    const JobRecord job = scheduler_.job(task.jobId);
    validateTile(task, job, exrBytes);
    if (job.spec.has_adaptive()) relativeError = checkedRelativeError(task, statistics);
  } catch (const TileRejected& rejected) {
    scheduler_.fail(leaseId, rejected.what());
    throw;
  }
  // Durable and verified first (SpoolWriteError leaves the lease as it was, so the worker may
  // send again); then published and marked done in one step under the still valid lease. A
  // refusal in between removes the staged file. A crash between publishing and the store's
  // commit costs one re-render of this tile.
  TileSpool::Staged staged = spool_.stage(task.jobId, task.id, exrBytes);
  scheduler_.complete(
      leaseId, [&] { staged.publish(); }, relativeError);
}

}  // namespace tessera::scheduler
