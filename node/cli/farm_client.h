#pragma once
// The client side of the job API, as `tessera submit|status|watch|cancel|retry`, the job-control
// verbs and the local farm use it. Errors come back as FarmCallError carrying the gRPC status.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {

struct FarmCallError : std::runtime_error {
  FarmCallError(grpc::StatusCode code, const std::string& message)
      : std::runtime_error(message), code(code) {}
  grpc::StatusCode code;
};

class FarmClient {
 public:
  FarmClient(const std::string& masterAddress, std::string clientToken,
             const std::filesystem::path& rootCertificate = {});

  // Every unary call ends after this long with DEADLINE_EXCEEDED (a stopped master does not
  // hang the client); a watch ends when no event came for this long plus its interval.
  void setCallTimeout(std::chrono::milliseconds timeout) { callTimeout_ = timeout; }

  std::string submit(const v1::JobSpec& spec);
  v1::JobStatus status(const std::string& jobId);
  // Every job, fetched page by page.
  std::vector<v1::JobStatus> list(bool includeFinished);
  v1::JobStatus cancel(const std::string& jobId);
  v1::JobStatus retry(const std::string& jobId);
  v1::JobStatus pause(const std::string& jobId);
  v1::JobStatus resume(const std::string& jobId);
  // Exactly one of: a frame, a frame and a tile index, a task id. Returns the tiles requeued.
  v1::RequeueResponse requeue(const std::string& jobId, std::optional<int> frame,
                              std::optional<uint32_t> tile, std::optional<uint64_t> taskId);
  v1::JobStatus setPriority(const std::string& jobId, uint32_t priority);
  v1::ListTasksResponse tasks(const std::string& jobId, std::optional<int> frame,
                              bool onlyTroubled);
  v1::ListWorkersResponse workers();
  // The job's finished frames and previews (path, size, content hash).
  std::vector<v1::OutputFile> listOutputs(const std::string& jobId);
  // Streams one of them from `offset`, calling `onChunk` for each piece; returns the file's
  // whole size as the master announced it.
  uint64_t fetchOutput(const std::string& jobId, const std::string& path, uint64_t offset,
                       const std::function<void(const std::string&)>& onChunk);
  // Of these content hashes, those the master's asset store lacks.
  std::vector<std::string> findMissingAssets(const std::vector<std::string>& hashes);
  // Streams `file` (of `size` bytes, hashing to `contentHash`) into the asset store in chunks.
  void uploadAsset(const std::string& contentHash, const std::filesystem::path& file,
                   uint64_t size);
  // Calls `onEvent` for every progress event; returns the final status.
  v1::JobStatus watch(const std::string& jobId, uint32_t minIntervalMs,
                      const std::function<void(const v1::JobStatus&)>& onEvent);

 private:
  std::unique_ptr<grpc::ClientContext> context() const;

  std::string token_;
  std::chrono::milliseconds callTimeout_{30000};
  std::unique_ptr<v1::JobService::Stub> stub_;
};

// One line for a status: "j-3 'shot' RUNNING 120/480 tiles, 2/12 frames, ETA 31 s".
std::string describeStatus(const v1::JobStatus& status);

}  // namespace tessera::node
