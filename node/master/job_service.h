#pragma once
// The client side of the master: submit, inspect, follow, cancel and retry jobs (client token),
// and control them (job_control_service.cpp).
#include "node/master/master_core.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {

class JobService final : public v1::JobService::Service {
 public:
  explicit JobService(MasterCore& core) : core_(core) {}

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         v1::SubmitJobResponse* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      v1::GetJobResponse* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::CancelJobResponse* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::WatchJobResponse>* writer) override;
  grpc::Status RetryJob(grpc::ServerContext* context, const v1::RetryJobRequest* request,
                        v1::RetryJobResponse* response) override;
  grpc::Status PauseJob(grpc::ServerContext* context, const v1::PauseJobRequest* request,
                        v1::PauseJobResponse* response) override;
  grpc::Status ResumeJob(grpc::ServerContext* context, const v1::ResumeJobRequest* request,
                         v1::ResumeJobResponse* response) override;
  grpc::Status Requeue(grpc::ServerContext* context, const v1::RequeueRequest* request,
                       v1::RequeueResponse* response) override;
  grpc::Status SetPriority(grpc::ServerContext* context, const v1::SetPriorityRequest* request,
                           v1::SetPriorityResponse* response) override;
  grpc::Status ListTasks(grpc::ServerContext* context, const v1::ListTasksRequest* request,
                         v1::ListTasksResponse* response) override;
  grpc::Status ListWorkers(grpc::ServerContext* context, const v1::ListWorkersRequest* request,
                           v1::ListWorkersResponse* response) override;
  // Frames out (output_service.cpp).
  grpc::Status ListOutputs(grpc::ServerContext* context, const v1::ListOutputsRequest* request,
                           v1::ListOutputsResponse* response) override;
  grpc::Status FetchOutput(grpc::ServerContext* context, const v1::FetchOutputRequest* request,
                           grpc::ServerWriter<v1::FetchOutputResponse>* writer) override;
  // Assets in (asset_upload_service.cpp).
  grpc::Status FindMissingAssets(grpc::ServerContext* context,
                                 const v1::FindMissingAssetsRequest* request,
                                 v1::FindMissingAssetsResponse* response) override;
  grpc::Status UploadAsset(grpc::ServerContext* context,
                           grpc::ServerReader<v1::UploadAssetRequest>* reader,
                           v1::UploadAssetResponse* response) override;

 private:
  MasterCore& core_;
};

}  // namespace tessera::node
