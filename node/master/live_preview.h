#pragma once
// A PNG of a frame while it renders: the tiles accepted so far, read back from the spool and
// placed in a frame-shaped image at most `maxSide` pixels on its longer side, the tiles still
// to come left black; an adaptive tile's sample passes so far are merged by sample count, as in
// the assembled frame. The web monitor shows it so a person sees the frame fill in.
#include <string>
#include <vector>

#include "scheduler/job_record.h"
#include "scheduler/task.h"
#include "scheduler/tile_spool.h"

namespace tessera::node {

// `doneTiles`: the frame's finished tile tasks. A tile missing from the spool or damaged is left
// black (the assembly renders it again). Throws ImageIoError only if the PNG cannot be encoded.
std::string livePreviewPng(const scheduler::TileSpool& spool, const scheduler::JobRecord& job,
                           const std::vector<scheduler::Task>& doneTiles, int maxSide);

}  // namespace tessera::node
