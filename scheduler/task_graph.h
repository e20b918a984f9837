#pragma once
// Turns a job into its task graph: per frame, tile tasks (a tile x a sample range), then one
// assembly task depending on all of them. Dependencies are explicit edges, so radiosity rounds
// slot in as further nodes that a frame's tiles depend on, without changing the scheduler.
#include <vector>

#include "scheduler/job_record.h"
#include "scheduler/task.h"

namespace tessera::scheduler {

// Task ids are taken from `nextTaskId` (incremented). Tiles are row-major per frame, the last
// row and column clipped to the image. Each of job.radiositySolves gets a gate task first; the
// tiles of its frames wait for it.
std::vector<Task> buildTaskGraph(const JobRecord& job, TaskId& nextTaskId);

// Number of tile tasks per frame for an image and tile size.
int tilesPerFrame(int width, int height, int tileSize);

}  // namespace tessera::scheduler
