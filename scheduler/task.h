#pragma once
// A node of a job's task graph. Tile tasks are leased to workers; assembly tasks run on the
// master once every tile of their frame is done; radiosity tasks are a solve's shooting rounds
// (leased) and its gate (done on the master), see radiosity_task.h.
#include <cstdint>
#include <string>
#include <vector>

namespace tessera::scheduler {

enum class TaskKind : int { Tile = 1, Assembly = 2, Radiosity = 3 };

enum class TaskState : int {
  Waiting = 0,    // some dependency is not done yet
  Ready = 1,      // may be leased (once notBeforeMs has passed)
  Leased = 2,     // a worker holds a lease on it
  Done = 3,       // result accepted
  Failed = 4,     // attempts exhausted
  Cancelled = 5,  // its job was cancelled
};

const char* toString(TaskKind kind);
const char* toString(TaskState state);

using TaskId = uint64_t;

struct Task {
  TaskId id = 0;
  std::string jobId;
  TaskKind kind = TaskKind::Tile;
  int frame = 0;
  // Tile rectangle [x0, x1) x [y0, y1) (the whole frame for assembly).
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  // Half-open range of sample indices of this pass.
  uint32_t sampleStart = 0, sampleEnd = 0;
  std::vector<TaskId> dependencies;
  TaskState state = TaskState::Waiting;
  int attempts = 0;         // failed or expired attempts so far
  int64_t notBeforeMs = 0;  // retry backoff: not leased before this time
  std::string lastError;
  // A sample pass of adaptive sampling, once done: the tile statistics' relative error its
  // worker uploaded (renderer/tile_statistics.h); -1 when none was.
  double relativeError = -1;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

}  // namespace tessera::scheduler
