#pragma once
// Radiosity solves in a job's task graph. A solve serves the frames whose radiosity input is the
// same (every frame of a static sequence). Its tasks:
//   - a gate, done on the master when the solve stops; those frames' tile tasks depend on it;
//   - a setup task, leased to a worker, that prepares the solve (its patch mesh) from the scene,
//     unless the master holds that preparation already;
//   - per round, shooter tasks (one part of the round's shooters each, by patch id modulo the
//     parts) leased to workers. The master creates round r + 1 after merging round r, since
//     only the merged state says whether there is a round r + 1 and whom it shoots.
// Radiosity tasks keep their coordinates in Task's integer fields, so the store needs no new
// columns: frame is the solve's first frame, x0 the solve, y0 the round (-1 for the gate, -2 for
// the setup), x1 the part and y1 the parts of the round.
#include <cstdint>
#include <vector>

#include "scheduler/task.h"

namespace tessera::scheduler {

struct RadiosityTaskInfo {
  int solve = 0;
  int round = -1;  // -1: the gate, -2: the setup
  int part = 0, parts = 0;
  bool gate() const { return round == -1; }
  bool setup() const { return round == -2; }
  bool shooter() const { return round >= 0; }
};

bool isRadiosityTask(const Task& task);
RadiosityTaskInfo radiosityInfo(const Task& task);

Task radiosityGate(const std::string& jobId, int solve, int firstFrame);
Task radiositySetup(const std::string& jobId, int solve, int firstFrame);

// The shooter tasks of one round of `shooters` split into `parts` parts (at most one per
// shooter), in part order. Ids are left for the scheduler to assign.
std::vector<Task> radiosityRoundTasks(const std::string& jobId, int solve, int firstFrame,
                                      int round, uint32_t shooters, int parts);

}  // namespace tessera::scheduler
