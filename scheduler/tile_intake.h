#pragma once
// The master's gate for tile results: a tile is accepted only with a valid lease and when it is
// exactly what the task asked for (bounds, channels, pixel type, a decodable EXR). A refused tile
// changes nothing on disk and sends its task back to the queue as a failed attempt.
#include <stdexcept>
#include <string>
#include <string_view>

#include "renderer/image_io/exr_image.h"
#include "scheduler/scheduler.h"
#include "scheduler/tile_spool.h"

namespace tessera::scheduler {

// A result that arrived under a valid lease but is not the tile its task asked for.
struct TileRejected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class TileIntake {
 public:
  TileIntake(Scheduler& scheduler, const TileSpool& spool) : scheduler_(scheduler), spool_(spool) {}

  // Throws LeaseRefused (nothing changes), TileRejected (the task is requeued) or
  // SpoolWriteError (nothing stored; the lease stands and the upload may be sent again).
  // `statistics` are required for the tiles of a job with adaptive sampling (and its decision
  // whether the tile gets another pass is taken from them), ignored otherwise.
  void accept(const std::string& leaseId, std::string_view exrBytes,
              const v1::TileStatistics* statistics = nullptr);

 private:
  Scheduler& scheduler_;
  const TileSpool& spool_;
};

// What the tile of `task` must be: its rectangle, the job's channels, tile compression and
// pixel type.
ExrTileExpectation tileExpectation(const Task& task, const JobRecord& job);

// The checks alone: throws TileRejected describing the first mismatch, naming the EXR header
// field (dataWindow, channels, compression, tiles, version) when the header is what differs.
void validateTile(const Task& task, const JobRecord& job, std::string_view exrBytes);

// The uploaded statistics of a sample pass: present, for the task's sample range, a finite
// estimate, no more samples than the pass has. Returns the relative error; throws TileRejected
// naming the field.
double checkedRelativeError(const Task& task, const v1::TileStatistics* statistics);

}  // namespace tessera::scheduler
