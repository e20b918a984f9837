#pragma once
// The worker side of the master: registration, pull leasing, heartbeats, chunked result upload,
// failure reports and content-hashed blobs (worker token).
#include "node/master/master_core.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {

class TaskService final : public v1::TaskService::Service {
 public:
  explicit TaskService(MasterCore& core) : core_(core) {}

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
  MasterCore& core_;
};

}  // namespace tessera::node
