#pragma once
// A stand-in master on 127.0.0.1 whose TaskService answers as a test scripts it: one task to
// hand out, upload answers in order, heartbeats that can be made slow. It records every call, so
// tests see exactly what a real FarmWorker does when the master misbehaves.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "farm_fixture.h"
#include "node/common/content_hash.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node::testing {

class ScriptedMaster final : public v1::TaskService::Service {
 public:
  ScriptedMaster() : sceneBytes_(smallScene(64, 32, 32).SerializeAsString()) {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(this);
    server_ = builder.BuildAndStart();
  }
  ~ScriptedMaster() override { server_->Shutdown(std::chrono::system_clock::now()); }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

  // Script, set before a worker starts.
  std::deque<grpc::StatusCode> uploadAnswers;  // then OK
  std::chrono::milliseconds firstHeartbeatDelay{0};
  uint32_t heartbeatIntervalMs = 100;

  // Record.
  std::mutex mutex;
  int uploads = 0;
  std::vector<std::string> failedLeases;
  std::vector<std::chrono::steady_clock::time_point> heartbeats;
  bool accepted = false;

  grpc::Status RegisterWorker(grpc::ServerContext*, const v1::RegisterWorkerRequest*,
                              v1::RegisterWorkerResponse* response) override {
    response->set_worker_id("w-scripted");
    response->set_heartbeat_interval_ms(heartbeatIntervalMs);
    response->set_max_chunk_bytes(1 << 20);
    return grpc::Status::OK;
  }

  grpc::Status LeaseTask(grpc::ServerContext*, const v1::LeaseTaskRequest* request,
                         v1::LeaseTaskResponse* response) override {
    {
      std::lock_guard lock(mutex);
      if (!leased_) {
        leased_ = true;
        auto* task = response->mutable_task();
        task->set_lease_id("l-1");
        task->set_job_id("j-1");
        task->set_task_id(1);
        task->set_frame(1);
        task->set_x1(32);
        task->set_y1(32);
        task->set_scene_hash(contentHash(sceneBytes_));
        return grpc::Status::OK;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(request->wait_ms(), 200u)));
    return grpc::Status::OK;
  }

  grpc::Status Heartbeat(grpc::ServerContext*, const v1::HeartbeatRequest*,
                         v1::HeartbeatResponse*) override {
    bool first = false;
    {
      std::lock_guard lock(mutex);
      heartbeats.push_back(std::chrono::steady_clock::now());
      first = heartbeats.size() == 1;
    }
    if (first) std::this_thread::sleep_for(firstHeartbeatDelay);
    return grpc::Status::OK;
  }

  grpc::Status UploadResult(grpc::ServerContext*,
                            grpc::ServerReader<v1::UploadResultRequest>* reader,
                            v1::UploadResultResponse* response) override {
    v1::UploadResultRequest message;
    while (reader->Read(&message)) {
    }
    std::lock_guard lock(mutex);
    ++uploads;
    if (!uploadAnswers.empty()) {
      const grpc::StatusCode code = uploadAnswers.front();
      uploadAnswers.pop_front();
      if (code != grpc::StatusCode::OK) return {code, "scripted refusal"};
    }
    accepted = true;
    response->set_accepted(true);
    return grpc::Status::OK;
  }

  grpc::Status FailTask(grpc::ServerContext*, const v1::FailTaskRequest* request,
                        v1::FailTaskResponse* response) override {
    std::lock_guard lock(mutex);
    failedLeases.push_back(request->lease_id());
    response->set_will_retry(true);
    return grpc::Status::OK;
  }

  grpc::Status GetAsset(grpc::ServerContext*, const v1::GetAssetRequest*,
                        grpc::ServerWriter<v1::GetAssetResponse>* writer) override {
    v1::GetAssetResponse message;
    message.set_total_bytes(sceneBytes_.size());
    message.set_chunk(sceneBytes_);
    writer->Write(message);
    return grpc::Status::OK;
  }

 private:
  std::string sceneBytes_;
  int port_ = 0;
  bool leased_ = false;
  std::unique_ptr<grpc::Server> server_;
};

}  // namespace tessera::node::testing
