#include "node/master/job_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>

#include "node/common/call_auth.h"
#include "node/common/invalid_job.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

// A watch sends an event at least this often, so that its client can tell an idle job from a
// master that is gone.
constexpr std::chrono::milliseconds kWatchKeepAlive{10000};

grpc::Status storeStatus(const scheduler::StoreError& error) {
  spdlog::error("{}", error.what());
  return {grpc::StatusCode::UNAVAILABLE, fmt::format("master: {}; retry later", error.what())};
}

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
    *response->mutable_status() = core_.status(id);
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
    *response->mutable_status() = core_.status(request->job_id());
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  }
}

grpc::Status JobService::ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                                  v1::ListJobsResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  const uint32_t limit = core_.options().limits.maxJobsPerPage;
  const uint32_t pageSize =
      request->page_size() == 0 ? limit : std::min(request->page_size(), limit);
  int64_t afterSeq = 0;
  if (!request->page_token().empty()) {
    const std::string& token = request->page_token();
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), afterSeq);
    if (error != std::errc() || end != token.data() + token.size() || afterSeq < 0)
      return {grpc::StatusCode::INVALID_ARGUMENT,
              "page_token: not a token from an earlier ListJobs answer"};
  }
  auto page = core_.scheduler().listPage(request->include_finished(), afterSeq, pageSize);
  for (auto& job : page.jobs) {
    core_.addRadiosityStatus(job);
    *response->add_jobs() = std::move(job);
  }
  if (page.more) response->set_next_page_token(std::to_string(page.lastSeq));
  return grpc::Status::OK;
}

grpc::Status JobService::CancelJob(grpc::ServerContext* context,
                                   const v1::CancelJobRequest* request,
                                   v1::CancelJobResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    core_.scheduler().cancel(request->job_id());
    core_.releaseEndedJobs();
    *response->mutable_status() = core_.status(request->job_id());
    spdlog::info("job {} cancelled", request->job_id());
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  } catch (const scheduler::StoreError& error) {
    return storeStatus(error);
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
      *event.mutable_status() = core_.status(request->job_id());
      if (!writer->Write(event)) return grpc::Status::OK;  // the client went away
      if (isFinal(event.status().state())) return grpc::Status::OK;
      // Next event: after the interval if anything changed, at once when the job ends, and
      // at least every kWatchKeepAlive.
      const auto sent = std::chrono::steady_clock::now();
      const auto next = sent + interval;
      const auto keepAlive = sent + std::max<std::chrono::milliseconds>(interval, kWatchKeepAlive);
      while (!context->IsCancelled()) {
        if (scheduler.waitsInterrupted())
          return {grpc::StatusCode::UNAVAILABLE, "master: shutting down; watch again later"};
        if (isFinal(core_.status(request->job_id()).state())) break;
        const auto now = std::chrono::steady_clock::now();
        const uint64_t current = scheduler.changeCount();
        if ((now >= next && current != seen) || now >= keepAlive) break;
        const auto until = now < next ? next : keepAlive;
        scheduler.waitForChange(current,
                                std::chrono::duration_cast<std::chrono::milliseconds>(until - now) +
                                    std::chrono::milliseconds(1));
      }
    }
    return {grpc::StatusCode::CANCELLED, "watch cancelled by the client"};
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  }
}

grpc::Status JobService::RetryJob(grpc::ServerContext* context, const v1::RetryJobRequest* request,
                                  v1::RetryJobResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    *response->mutable_status() = core_.retry(request->job_id());
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, missing.what()};
  } catch (const scheduler::JobNotRetryable& refused) {
    return {grpc::StatusCode::FAILED_PRECONDITION, refused.what()};
  } catch (const scheduler::StoreError& error) {
    return storeStatus(error);
  }
}

}  // namespace tessera::node
