// The scheduler's counters and its tasks counted by state, read when /metrics is scraped.
#include "scheduler/scheduler.h"

namespace tessera::scheduler {

SchedulerCounters Scheduler::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

TaskCounts Scheduler::taskCounts() const {
  std::lock_guard lock(mutex_);
  TaskCounts counts;
  for (const auto& [id, task] : tasks_) {
    const auto job = jobs_.find(task.jobId);
    const v1::JobState state = job == jobs_.end() ? v1::JOB_CANCELLED : job->second.record.state;
    const bool ended =
        state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED;
    if (ended && task.state != TaskState::Done && task.state != TaskState::Failed) continue;
    ++counts[{task.kind, task.state}];
  }
  return counts;
}

}  // namespace tessera::scheduler
