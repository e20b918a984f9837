#pragma once
// Builds a finished frame from its spooled tiles and moves it into place atomically (with a PNG
// preview beside it when the job asks for one). Tiles are combined in the graph's fixed order, so
// the bytes of the frame do not depend on which worker sent which tile first.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "scheduler/job_record.h"
#include "scheduler/task.h"
#include "scheduler/tile_spool.h"

namespace tessera::scheduler {

// Finished tiles whose spooled files turned out missing or damaged: render them again.
struct TilesToRedo : std::runtime_error {
  TilesToRedo(std::vector<TaskId> ids, const std::string& message)
      : std::runtime_error(message), taskIds(std::move(ids)) {}
  std::vector<TaskId> taskIds;
};

// A frame's finished tile tasks grouped by tile, in the order of each tile's first task, each
// group in sample order: the tile's sample passes (one per tile without adaptive sampling).
std::vector<std::vector<Task>> samplePassesByTile(const std::vector<Task>& tiles);

class FrameAssembler {
 public:
  FrameAssembler(std::filesystem::path outputRoot, const TileSpool& spool)
      : outputRoot_(std::move(outputRoot)), spool_(spool) {}

  // Writes frame `assembly.frame` of `job` from `tiles` (all done, in graph order; a tile's
  // sample passes are merged by sample count, mergeSamplePasses) and returns
  // its path relative to the output root. Throws TilesToRedo listing every unusable spooled
  // tile, ImageIoError / std::runtime_error naming the file on other failures; nothing partial
  // is left at the output path.
  std::string assemble(const JobRecord& job, const Task& assembly,
                       const std::vector<Task>& tiles) const;

 private:
  std::filesystem::path outputRoot_;
  const TileSpool& spool_;
};

}  // namespace tessera::scheduler
