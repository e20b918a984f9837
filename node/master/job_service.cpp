#include "node/master/job_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "node/common/call_auth.h"
#include "node/common/invalid_job.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

bool isFinal(v1::JobState state) {
  return state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED;
}

}  // namespace

grpc::Status JobService::SubmitJob(grpc::ServerContext* context,
                                   const v1::SubmitJobRequest* request,
                                   v1::SubmitJobResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    const std::string id = core_.submit(request->spec());
    response->set_job_id(id);
    *response->mutable_status() = core_.scheduler().status(id);
    spdlog::info("job {} submitted: '{}'", id, request->spec().name());
    return grpc::Status::OK;
  } catch (const InvalidJob& invalid) {
    return {grpc::StatusCode::INVALID_ARGUMENT, invalid.what()};
  } catch (const ConfinedPathError& invalid) {
    return {grpc::StatusCode::INVALID_ARGUMENT, invalid.what()};
  } catch (const scheduler::StoreError& error) {
    // Not acknowledged, so not promised: the master keeps serving and the client may retry.
    spdlog::error("{}", error.what());
    return {grpc::StatusCode::UNAVAILABLE, fmt::format("master: {}; retry later", error.what())};
  } catch (const std::exception& error) {
    return {grpc::StatusCode::INTERNAL, error.what()};
  }
}

grpc::Status JobService::GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                                v1::GetJobResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    *response->mutable_status() = core_.scheduler().status(request->job_id());
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  }
}

grpc::Status JobService::ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                                  v1::ListJobsResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  for (auto& job : core_.scheduler().list(request->include_finished()))
    *response->add_jobs() = std::move(job);
  return grpc::Status::OK;
}

grpc::Status JobService::CancelJob(grpc::ServerContext* context,
                                   const v1::CancelJobRequest* request,
                                   v1::CancelJobResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    core_.scheduler().cancel(request->job_id());
    *response->mutable_status() = core_.scheduler().status(request->job_id());
    spdlog::info("job {} cancelled", request->job_id());
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  } catch (const scheduler::StoreError& error) {
    spdlog::error("{}", error.what());
    return {grpc::StatusCode::UNAVAILABLE, fmt::format("master: {}; retry later", error.what())};
  }
}

grpc::Status JobService::WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                                  grpc::ServerWriter<v1::WatchJobResponse>* writer) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  const auto interval = std::chrono::milliseconds(
      request->min_interval_ms() == 0 ? 500 : std::min(request->min_interval_ms(), 60000u));
  auto& scheduler = core_.scheduler();
  try {
    v1::WatchJobResponse event;
    while (!context->IsCancelled()) {
      const uint64_t seen = scheduler.changeCount();
      *event.mutable_status() = scheduler.status(request->job_id());
      if (!writer->Write(event)) return grpc::Status::OK;  // the client went away
      if (isFinal(event.status().state())) return grpc::Status::OK;
      // Next event: after the interval if anything changed, at once when the job ends.
      const auto next = std::chrono::steady_clock::now() + interval;
      while (!context->IsCancelled()) {
        if (isFinal(scheduler.status(request->job_id()).state())) break;
        const auto now = std::chrono::steady_clock::now();
        const uint64_t current = scheduler.changeCount();
        if (now >= next && current != seen) break;
        scheduler.waitForChange(
            current, now < next ? std::chrono::duration_cast<std::chrono::milliseconds>(next - now)
                                : std::chrono::milliseconds(5000));
      }
    }
    return {grpc::StatusCode::CANCELLED, "watch cancelled by the client"};
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  }
}

}  // namespace tessera::node
