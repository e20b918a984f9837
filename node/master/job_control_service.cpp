// JobService's control calls: pause, resume, requeue, priority, and the task and worker views.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "node/common/call_auth.h"
#include "node/master/job_service.h"

namespace tessera::node {
namespace {

// Tasks in one ListTasks answer: keeps it well under gRPC's message limit.
constexpr int kMaxTasksPerAnswer = 20000;

// Checks the client token, runs `action` and maps the scheduler's refusals onto gRPC codes.
template <typename Action>
grpc::Status control(MasterCore& core, const grpc::ServerContext& context, Action&& action) {
  if (auto status = authorizeCall(context, core.options().clientToken, "client"); !status.ok())
    return status;
  try {
    action();
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, fmt::format("job_id: {}", missing.what())};
  } catch (const scheduler::InvalidControl& invalid) {
    return {grpc::StatusCode::INVALID_ARGUMENT, invalid.what()};
  } catch (const scheduler::ControlRefused& refused) {
    return {grpc::StatusCode::FAILED_PRECONDITION, refused.what()};
  } catch (const scheduler::StoreError& error) {
    spdlog::error("{}", error.what());
    return {grpc::StatusCode::UNAVAILABLE, fmt::format("master: {}; retry later", error.what())};
  }
}

v1::TaskStatus describeTask(const scheduler::TaskView& view) {
  const scheduler::Task& task = view.task;
  v1::TaskStatus status;
  status.set_task_id(task.id);
  status.set_kind(scheduler::toString(task.kind));
  status.set_frame(task.frame);
  status.set_tile(view.tile);
  status.set_x0(task.x0);
  status.set_y0(task.y0);
  status.set_x1(task.x1);
  status.set_y1(task.y1);
  status.set_state(scheduler::toString(task.state));
  status.set_attempts(static_cast<uint32_t>(task.attempts));
  status.set_last_error(task.lastError);
  for (const auto& attempt : view.history) {
    auto* entry = status.add_history();
    entry->set_worker_id(attempt.workerId);
    entry->set_started_unix_ms(attempt.startedMs);
    entry->set_ended_unix_ms(attempt.endedMs);
    entry->set_outcome(attempt.outcome);
    entry->set_error(attempt.error);
  }
  return status;
}

bool troubled(const scheduler::TaskView& view) {
  if (!view.task.lastError.empty() || view.task.attempts > 0 || view.history.size() > 1)
    return true;
  for (const auto& attempt : view.history)
    if (!attempt.error.empty()) return true;
  return false;
}

}  // namespace

grpc::Status JobService::PauseJob(grpc::ServerContext* context, const v1::PauseJobRequest* request,
                                  v1::PauseJobResponse* response) {
  return control(core_, *context, [&] {
    *response->mutable_status() = core_.scheduler().pause(request->job_id());
    spdlog::info("job {} paused", request->job_id());
  });
}

grpc::Status JobService::ResumeJob(grpc::ServerContext* context,
                                   const v1::ResumeJobRequest* request,
                                   v1::ResumeJobResponse* response) {
  return control(core_, *context, [&] {
    *response->mutable_status() = core_.scheduler().resume(request->job_id());
    spdlog::info("job {} resumed", request->job_id());
  });
}

grpc::Status JobService::Requeue(grpc::ServerContext* context, const v1::RequeueRequest* request,
                                 v1::RequeueResponse* response) {
  return control(core_, *context, [&] {
    scheduler::RequeueTarget target;
    if (request->has_frame()) target.frame = request->frame();
    if (request->has_tile()) target.tile = request->tile();
    if (request->has_task_id()) target.taskId = request->task_id();
    if (target.tile && !target.frame)
      throw scheduler::InvalidControl("tile: give the frame the tile belongs to");
    response->set_tasks_requeued(static_cast<uint32_t>(core_.requeue(request->job_id(), target)));
    *response->mutable_status() = core_.scheduler().status(request->job_id());
  });
}

grpc::Status JobService::SetPriority(grpc::ServerContext* context,
                                     const v1::SetPriorityRequest* request,
                                     v1::SetPriorityResponse* response) {
  return control(core_, *context, [&] {
    *response->mutable_status() =
        core_.scheduler().setPriority(request->job_id(), request->priority());
    spdlog::info("job {}: priority {}", request->job_id(), request->priority());
  });
}

grpc::Status JobService::ListTasks(grpc::ServerContext* context,
                                   const v1::ListTasksRequest* request,
                                   v1::ListTasksResponse* response) {
  return control(core_, *context, [&] {
    std::optional<int> frame;
    if (request->has_frame()) frame = request->frame();
    for (const auto& view : core_.scheduler().tasksOf(request->job_id(), frame)) {
      if (request->only_troubled() && !troubled(view)) continue;
      if (response->tasks_size() >= kMaxTasksPerAnswer) {
        response->set_truncated(true);
        break;
      }
      *response->add_tasks() = describeTask(view);
    }
  });
}

grpc::Status JobService::ListWorkers(grpc::ServerContext* context, const v1::ListWorkersRequest*,
                                     v1::ListWorkersResponse* response) {
  return control(core_, *context, [&] {
    const int64_t lostAfter = core_.options().scheduling.leaseDurationMs;
    for (auto& worker : core_.workers().list(core_.scheduler(), core_.nowMs(), lostAfter))
      *response->add_workers() = std::move(worker);
  });
}

}  // namespace tessera::node
