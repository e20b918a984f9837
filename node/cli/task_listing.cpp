#include "node/cli/task_listing.h"

#include <fmt/format.h>

namespace tessera::node {

std::string describeTasks(const v1::ListTasksResponse& listing) {
  std::string text;
  for (const auto& task : listing.tasks()) {
    if (!text.empty()) text += "\n";
    if (task.kind() == "tile")
      text +=
          fmt::format("task {} tile {} of frame {} [{},{} {},{}) {}", task.task_id(), task.tile(),
                      task.frame(), task.x0(), task.y0(), task.x1(), task.y1(), task.state());
    else
      text += fmt::format("task {} {} of frame {} {}", task.task_id(), task.kind(), task.frame(),
                          task.state());
    if (task.attempts() > 0)
      text +=
          fmt::format(", {} failed attempt{}", task.attempts(), task.attempts() == 1 ? "" : "s");
    if (!task.last_error().empty()) text += "; last error: " + task.last_error();
    for (const auto& attempt : task.history()) {
      text += fmt::format("\n  {} {}", attempt.worker_id().empty() ? "master" : attempt.worker_id(),
                          attempt.outcome());
      if (attempt.ended_unix_ms() > 0)
        text += fmt::format(" after {:.1f} s",
                            (attempt.ended_unix_ms() - attempt.started_unix_ms()) / 1000.0);
      if (!attempt.error().empty()) text += ": " + attempt.error();
    }
  }
  if (listing.truncated()) text += "\n(more tasks left out: narrow with --frame or --troubled)";
  return text;
}

std::string describeWorkers(const v1::ListWorkersResponse& workers, int64_t nowUnixMs) {
  std::string text;
  for (const auto& worker : workers.workers()) {
    if (!text.empty()) text += "\n";
    text +=
        fmt::format("{} {} {} threads {} {} tiles done, last heartbeat {:.1f} s ago",
                    worker.worker_id(), worker.hostname().empty() ? "?" : worker.hostname(),
                    worker.threads(), v1::WorkerState_Name(worker.state()).substr(7),
                    worker.tiles_done(), (nowUnixMs - worker.last_heartbeat_unix_ms()) / 1000.0);
    for (const auto& task : worker.current_tasks())
      text += fmt::format("\n  {} frame {} tile {} (task {})", task.job_id(), task.frame(),
                          task.tile(), task.task_id());
  }
  return text;
}

}  // namespace tessera::node
