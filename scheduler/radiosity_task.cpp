#include "scheduler/radiosity_task.h"

#include <algorithm>

namespace tessera::scheduler {

bool isRadiosityTask(const Task& task) {
  return task.kind == TaskKind::Radiosity;
}

RadiosityTaskInfo radiosityInfo(const Task& task) {
  RadiosityTaskInfo info;
  info.solve = task.x0;
  info.round = task.y0;
  info.part = task.x1;
  info.parts = task.y1;
  return info;
}

namespace {

Task radiosityTask(const std::string& jobId, int solve, int firstFrame, int round,
                   TaskState state) {
  Task task;
  task.jobId = jobId;
  task.kind = TaskKind::Radiosity;
  task.frame = firstFrame;
  task.x0 = solve;
  task.y0 = round;
  task.state = state;
  return task;
}

}  // namespace

Task radiosityGate(const std::string& jobId, int solve, int firstFrame) {
  // Done by the master, never leased.
  return radiosityTask(jobId, solve, firstFrame, -1, TaskState::Waiting);
}

Task radiositySetup(const std::string& jobId, int solve, int firstFrame) {
  return radiosityTask(jobId, solve, firstFrame, -2, TaskState::Ready);
}

std::vector<Task> radiosityRoundTasks(const std::string& jobId, int solve, int firstFrame,
                                      int round, uint32_t shooters, int parts) {
  const uint32_t count = std::clamp<uint32_t>(static_cast<uint32_t>(std::max(parts, 1)), 1,
                                              std::max<uint32_t>(shooters, 1));
  std::vector<Task> tasks;
  for (uint32_t p = 0; p < count; ++p) {
    Task task = radiosityTask(jobId, solve, firstFrame, round, TaskState::Ready);
    task.x1 = static_cast<int>(p);
    task.y1 = static_cast<int>(count);
    tasks.push_back(task);
  }
  return tasks;
}

}  // namespace tessera::scheduler
