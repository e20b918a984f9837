#pragma once
// A stand-in master on 127.0.0.1 whose TaskService answers as a test scripts it: tile tasks to
// hand out (one by default), upload answers in order, a hook that can hold an upload's answer,
// heartbeats that can be made slow. It records every call, so
// tests see exactly what a real FarmWorker does when the master misbehaves.
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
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
  ScriptedMaster() : sceneBytes_(smallScene(32 * kMostTasks, 32, 32).SerializeAsString()) {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(this);
    server_ = builder.BuildAndStart();
  }
  ~ScriptedMaster() override { server_->Shutdown(std::chrono::system_clock::now()); }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

  static constexpr int kMostTasks = 4;

  // Script, set before a worker starts.
  int tasks = 1;  // tiles "l-1", "l-2", ... from the left, 32 x 32 each, at most kMostTasks
  std::deque<grpc::StatusCode> uploadAnswers;  // then OK
  // Called (without `mutex`) with an upload's lease id once its bytes are read, before it is
  // answered: a test may hold the answer there.
  std::function<void(const std::string&)> beforeUploadAnswer;
  std::chrono::milliseconds firstHeartbeatDelay{0};
  uint32_t heartbeatIntervalMs = 100;

  // Record.
  std::mutex mutex;
  int uploads = 0;
  std::vector<std::string> failedLeases;
  std::vector<std::chrono::steady_clock::time_point> heartbeats;
  bool accepted = false;
  std::vector<std::string> acceptedLeases;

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
      if (leased_ < std::min(tasks, kMostTasks)) {
        const int number = ++leased_;
        auto* task = response->mutable_task();
        task->set_lease_id("l-" + std::to_string(number));
        task->set_job_id("j-1");
        task->set_task_id(number);
        task->set_frame(1);
        task->set_x0(32 * (number - 1));
        task->set_x1(32 * number);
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
    std::string leaseId;
    while (reader->Read(&message))
      if (!message.lease_id().empty()) leaseId = message.lease_id();
    if (beforeUploadAnswer) beforeUploadAnswer(leaseId);
    std::lock_guard lock(mutex);
    ++uploads;
    if (!uploadAnswers.empty()) {
      const grpc::StatusCode code = uploadAnswers.front();
      uploadAnswers.pop_front();
      if (code != grpc::StatusCode::OK) return {code, "scripted refusal"};
    }
    accepted = true;
    acceptedLeases.push_back(leaseId);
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
  int leased_ = 0;
  std::unique_ptr<grpc::Server> server_;
};

// How runWorkerAgainst runs its worker.
struct ScriptedRun {
  bool prefetch = true;
  std::chrono::milliseconds linger{0};  // kept running this long after `done` held
};

// Runs one worker against `master` until `done` holds (then `run.linger` more), the worker
// returns, or 30 s pass; then stops it. Returns what FarmWorker::run returned.
inline int runWorkerAgainst(ScriptedMaster& master, std::shared_ptr<TileBackend> backend,
                            const std::function<bool()>& done, ScriptedRun run = {}) {
  WorkerOptions options;
  options.masterAddress = master.address();
  options.token = "t";
  options.threads = 1;
  options.backend = std::move(backend);
  options.leaseWaitMs = 100;
  options.prefetch = run.prefetch;
  options.cacheDirectory = scratch("cache");
  FarmWorker worker(options);
  std::atomic<bool> stop{false};
  std::atomic<bool> returned{false};
  int code = -1;
  std::thread thread([&] {
    code = worker.run(stop);
    returned = true;
  });
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!returned && !done() && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!returned) std::this_thread::sleep_for(run.linger);
  stop = true;
  thread.join();
  std::filesystem::remove_all(options.cacheDirectory);
  return code;
}

}  // namespace tessera::node::testing
