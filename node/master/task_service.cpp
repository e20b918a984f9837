#include "node/master/task_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <optional>

#include "node/common/call_auth.h"

namespace tessera::node {
namespace {

grpc::Status leaseStatus(const scheduler::LeaseRefused& refused) {
  return {grpc::StatusCode::FAILED_PRECONDITION, refused.what()};
}

// The master keeps serving; the change is retried by the next commit, so the call may be too.
grpc::Status storeStatus(const scheduler::StoreError& error) {
  spdlog::error("{}", error.what());
  return {grpc::StatusCode::UNAVAILABLE, fmt::format("master: {}; retry later", error.what())};
}

// PERMISSION_DENIED unless the worker id a request names is the caller's own.
grpc::Status requireOwnWorkerId(const std::string& claimed, const std::string& caller) {
  if (claimed == caller) return grpc::Status::OK;
  return {grpc::StatusCode::PERMISSION_DENIED,
          fmt::format("worker_id: '{}' is not the calling worker ({})", claimed, caller)};
}

// PERMISSION_DENIED unless the lease is valid and held by `workerId`; nothing changes either
// way. A lease never changes hands, so the answer still holds when the caller acts on it.
grpc::Status requireOwnLease(scheduler::Scheduler& scheduler, const std::string& leaseId,
                             const std::string& workerId) {
  try {
    if (scheduler.leaseInfo(leaseId).workerId != workerId)
      return {grpc::StatusCode::PERMISSION_DENIED,
              fmt::format("lease_id: lease {} is not held by worker {}", leaseId, workerId)};
    return grpc::Status::OK;
  } catch (const scheduler::LeaseRefused& refused) {
    return leaseStatus(refused);
  }
}

std::string metadataValue(const grpc::ServerContext& context, const char* key) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find(key);
  return it == metadata.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

}  // namespace

TaskService::TaskService(MasterCore& core)
    : core_(core),
      sessions_(core.options().throwawayState
                    ? std::filesystem::path()
                    : core.options().dataDirectory / "worker-session.key") {}

grpc::Status TaskService::authorizeWorker(const grpc::ServerContext& context,
                                          std::string* workerId) const {
  if (auto status = authorizeCall(context, core_.options().workerToken, "worker"); !status.ok())
    return status;
  std::string claimed = metadataValue(context, kWorkerIdKey);
  if (claimed.empty())
    return {grpc::StatusCode::PERMISSION_DENIED,
            fmt::format("no worker session: call RegisterWorker, then send its worker_id and "
                        "session_key as '{}' and '{}' metadata",
                        kWorkerIdKey, kWorkerSessionKey)};
  if (!sessions_.valid(claimed, metadataValue(context, kWorkerSessionKey)))
    return {grpc::StatusCode::PERMISSION_DENIED,
            fmt::format("worker session: the key is not the one RegisterWorker gave worker '{}' "
                        "(register again)",
                        claimed)};
  core_.workers().contact(claimed, core_.nowMs());
  *workerId = std::move(claimed);
  return grpc::Status::OK;
}

grpc::Status TaskService::RegisterWorker(grpc::ServerContext* context,
                                         const v1::RegisterWorkerRequest* request,
                                         v1::RegisterWorkerResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().workerToken, "worker"); !status.ok())
    return status;
  const std::string id = core_.registerWorker(*request);
  response->set_worker_id(id);
  response->set_session_key(sessions_.keyOf(id));
  response->set_heartbeat_interval_ms(core_.options().heartbeatIntervalMs);
  response->set_max_chunk_bytes(core_.options().limits.maxChunkBytes);
  return grpc::Status::OK;
}

grpc::Status TaskService::LeaseTask(grpc::ServerContext* context,
                                    const v1::LeaseTaskRequest* request,
                                    v1::LeaseTaskResponse* response) {
  std::string worker;
  if (auto status = authorizeWorker(*context, &worker); !status.ok()) return status;
  if (auto status = requireOwnWorkerId(request->worker_id(), worker); !status.ok()) return status;
  if (request->wait_ms() > 10000)
    return {grpc::StatusCode::INVALID_ARGUMENT, "wait_ms: at most 10000"};
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(request->wait_ms());
  auto& scheduler = core_.scheduler();
  while (true) {
    if (auto grant = scheduler.lease(worker)) {
      *response->mutable_task() = core_.assignment(*grant);
      return grpc::Status::OK;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || context->IsCancelled() || scheduler.waitsInterrupted())
      return grpc::Status::OK;
    // Backoff delays end without any event, so the wait is capped.
    scheduler.waitForWork(
        std::min(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now),
                 std::chrono::milliseconds(50)));
  }
}

grpc::Status TaskService::Heartbeat(grpc::ServerContext* context,
                                    const v1::HeartbeatRequest* request,
                                    v1::HeartbeatResponse* response) {
  std::string worker;
  if (auto status = authorizeWorker(*context, &worker); !status.ok()) return status;
  if (auto status = requireOwnWorkerId(request->worker_id(), worker); !status.ok()) return status;
  const std::vector<std::string> leases(request->lease_ids().begin(), request->lease_ids().end());
  // Only the caller's own leases are extended; any other is reported as one to stop.
  const auto result = core_.scheduler().heartbeat(worker, leases);
  for (const auto& id : result.stopLeaseIds) response->add_stop_lease_ids(id);
  response->set_deadline_unix_ms(result.deadlineMs);
  return grpc::Status::OK;
}

grpc::Status TaskService::UploadResult(grpc::ServerContext* context,
                                       grpc::ServerReader<v1::UploadResultRequest>* reader,
                                       v1::UploadResultResponse* response) {
  std::string worker;
  if (auto status = authorizeWorker(*context, &worker); !status.ok()) return status;
  const FarmLimits& limits = core_.options().limits;
  v1::UploadResultRequest message;
  if (!reader->Read(&message)) return {grpc::StatusCode::INVALID_ARGUMENT, "upload: empty stream"};
  const std::string leaseId = message.lease_id();
  if (leaseId.empty())
    return {grpc::StatusCode::INVALID_ARGUMENT, "lease_id: required in the first message"};
  if (message.total_bytes() == 0 || message.total_bytes() > limits.maxUploadBytes)
    return {grpc::StatusCode::INVALID_ARGUMENT,
            fmt::format("total_bytes: {} is outside [1, {}]", message.total_bytes(),
                        limits.maxUploadBytes)};
  // Refuse a dead lease, or another worker's, before reading megabytes for nothing. A result
  // under the caller's own expired lease shows it was alive: that expiry is not charged.
  if (auto status = requireOwnLease(core_.scheduler(), leaseId, worker); !status.ok()) {
    core_.scheduler().forgiveExpiry(leaseId, worker);
    return status;
  }
  scheduler::Task task;
  try {
    task = core_.scheduler().checkLease(leaseId);
  } catch (const scheduler::LeaseRefused& refused) {
    return leaseStatus(refused);
  }
  const uint64_t total = message.total_bytes();
  const std::optional<v1::TileStatistics> statistics =
      message.has_statistics() ? std::optional(message.statistics()) : std::nullopt;
  // The whole tile is held until it is checked and spooled; all uploads together stay within
  // the budget, and one that finds no room soon is told to come back (the worker sends again).
  if (total > core_.uploadBudget().capacity())
    return {grpc::StatusCode::INVALID_ARGUMENT,
            fmt::format("total_bytes: {} is more than the master holds in flight ({})", total,
                        core_.uploadBudget().capacity())};
  if (!core_.uploadBudget().acquire(total, std::chrono::seconds(5)))
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "upload: the master's upload memory is in use; send again later"};
  ByteBudget::Hold hold(core_.uploadBudget(), total);
  std::string bytes;
  bytes.reserve(total);
  do {
    if (message.chunk().size() > limits.maxChunkBytes)
      return {grpc::StatusCode::INVALID_ARGUMENT,
              fmt::format("chunk: {} bytes, the limit is {}", message.chunk().size(),
                          limits.maxChunkBytes)};
    if (bytes.size() + message.chunk().size() > total)
      return {grpc::StatusCode::INVALID_ARGUMENT,
              fmt::format("chunk: more than total_bytes {} sent", total)};
    bytes += message.chunk();
    core_.metrics().tileBytesUploaded(message.chunk().size());
  } while (reader->Read(&message));
  if (bytes.size() != total)
    return {grpc::StatusCode::INVALID_ARGUMENT,
            fmt::format("upload: stream ended after {} of total_bytes {}", bytes.size(), total)};
  try {
    if (task.kind == scheduler::TaskKind::Radiosity)
      core_.acceptRadiosity(task, leaseId, bytes);
    else
      core_.intake().accept(leaseId, bytes, statistics ? &*statistics : nullptr);
  } catch (const scheduler::LeaseRefused& refused) {
    return leaseStatus(refused);
  } catch (const RadiosityResultRejected& rejected) {
    spdlog::warn("refused a radiosity result under lease {}: {}", leaseId, rejected.what());
    return {grpc::StatusCode::INVALID_ARGUMENT, rejected.what()};
  } catch (const scheduler::TileRejected& rejected) {
    spdlog::warn("refused a tile under lease {}: {}", leaseId, rejected.what());
    return {grpc::StatusCode::INVALID_ARGUMENT, rejected.what()};
  } catch (const scheduler::StoreError& error) {
    return storeStatus(error);
  } catch (const scheduler::SpoolWriteError& error) {
    // The master's disk, not the tile: the lease stands and the worker sends it again later.
    spdlog::error("cannot spool the tile of lease {}: {}", leaseId, error.what());
    return {grpc::StatusCode::UNAVAILABLE, error.what()};
  } catch (const std::exception& error) {
    return {grpc::StatusCode::INTERNAL, error.what()};
  }
  response->set_accepted(true);
  return grpc::Status::OK;
}

grpc::Status TaskService::FailTask(grpc::ServerContext* context, const v1::FailTaskRequest* request,
                                   v1::FailTaskResponse* response) {
  std::string worker;
  if (auto status = authorizeWorker(*context, &worker); !status.ok()) return status;
  if (auto status = requireOwnWorkerId(request->worker_id(), worker); !status.ok()) return status;
  if (auto status = requireOwnLease(core_.scheduler(), request->lease_id(), worker); !status.ok())
    return status;
  try {
    spdlog::warn("worker {} failed lease {}: {}", request->worker_id(), request->lease_id(),
                 request->error());
    response->set_will_retry(core_.scheduler().fail(request->lease_id(), request->error()));
    return grpc::Status::OK;
  } catch (const scheduler::LeaseRefused& refused) {
    return leaseStatus(refused);
  } catch (const scheduler::StoreError& error) {
    return storeStatus(error);
  }
}

grpc::Status TaskService::GetAsset(grpc::ServerContext* context, const v1::GetAssetRequest* request,
                                   grpc::ServerWriter<v1::GetAssetResponse>* writer) {
  std::string worker;
  if (auto status = authorizeWorker(*context, &worker); !status.ok()) return status;
  if (auto status = requireOwnWorkerId(request->worker_id(), worker); !status.ok()) return status;
  // Only what a job the caller is working on needs: the worker token alone reads nothing.
  bool needed = false;
  for (const auto& lease : core_.scheduler().leasesOf(worker))
    needed = needed || core_.jobNeedsBlob(lease.jobId, request->content_hash());
  if (!needed)
    return {grpc::StatusCode::PERMISSION_DENIED,
            fmt::format("content_hash: worker {} holds no lease of a job that needs blob {}",
                        worker, request->content_hash())};
  // Streamed a piece at a time: a large asset is never held whole in the master's memory.
  v1::GetAssetResponse message;
  bool first = true;
  const auto result =
      core_.blobs().stream(request->content_hash(), core_.options().limits.maxChunkBytes,
                           [&](std::string_view piece, uint64_t total) {
                             if (first) message.set_total_bytes(total);
                             message.set_chunk(std::string(piece));
                             first = false;
                             const bool written = writer->Write(message);
                             message.clear_total_bytes();
                             return written;
                           });
  switch (result) {
    case BlobStore::Streamed::Sent:
    case BlobStore::Streamed::Stopped:  // the worker went away
      break;
    case BlobStore::Streamed::Unknown:
    case BlobStore::Streamed::Refused:
      return {grpc::StatusCode::NOT_FOUND,
              fmt::format("content_hash: no blob {}", request->content_hash())};
    case BlobStore::Streamed::Changed:
      return {grpc::StatusCode::DATA_LOSS,
              fmt::format("content_hash: blob {} changed on the master since the job was "
                          "submitted; discard what was sent",
                          request->content_hash())};
  }
  return grpc::Status::OK;
}

}  // namespace tessera::node
