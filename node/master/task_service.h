#pragma once
// The worker side of the master: registration, pull leasing, heartbeats, chunked result upload,
// failure reports and content-hashed blobs (worker token). Every call after RegisterWorker must
// carry the caller's worker session; a worker acts only as itself, on its own leases, and reads
// only the blobs of jobs it holds a lease of.
#include "node/master/master_core.h"
#include "node/master/worker_sessions.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {

class TaskService final : public v1::TaskService::Service {
 public:
  // The session secret lives in the master's data directory.
  explicit TaskService(MasterCore& core);

  grpc::Status RegisterWorker(grpc::ServerContext* context,
                              const v1::RegisterWorkerRequest* request,
                              v1::RegisterWorkerResponse* response) override;
  grpc::Status LeaseTask(grpc::ServerContext* context, const v1::LeaseTaskRequest* request,
                         v1::LeaseTaskResponse* response) override;
  grpc::Status Heartbeat(grpc::ServerContext* context, const v1::HeartbeatRequest* request,
                         v1::HeartbeatResponse* response) override;
  grpc::Status UploadResult(grpc::ServerContext* context,
                            grpc::ServerReader<v1::UploadResultRequest>* reader,
                            v1::UploadResultResponse* response) override;
  grpc::Status FailTask(grpc::ServerContext* context, const v1::FailTaskRequest* request,
                        v1::FailTaskResponse* response) override;
  grpc::Status GetAsset(grpc::ServerContext* context, const v1::GetAssetRequest* request,
                        grpc::ServerWriter<v1::GetAssetResponse>* writer) override;

 private:
  // The worker token and a valid worker session; `workerId` is then the caller's.
  grpc::Status authorizeWorker(const grpc::ServerContext& context, std::string* workerId) const;

  MasterCore& core_;
  WorkerSessions sessions_;
};

}  // namespace tessera::node
