// Every RPC of both services, unary and streaming, against every way of being the wrong caller:
// no token, a wrong token, the other role's token, and (worker calls) a worker id that is not
// the caller's. Each is refused with its status and a message, and changes nothing.
#include <gtest/gtest.h>

#include <functional>
#include <tuple>

#include "farm_fixture.h"
#include "node/common/content_hash.h"
#include "worker_calls.h"

namespace tessera::node {
namespace {

using testing::Caller;

// One RPC made as `caller`, naming `workerId` where the request has a worker id.
using Call = std::function<grpc::Status(const Caller& caller, const std::string& workerId)>;
using Calls = std::vector<std::pair<std::string, Call>>;

int methodCount(const char* service) {
  return v1::JobSpec::descriptor()->file()->FindServiceByName(service)->method_count();
}

class AuthMatrix : public ::testing::Test {
 protected:
  void SetUp() override {
    farm.startMaster();
    jobs = v1::JobService::NewStub(
        grpc::CreateChannel(farm.address(), grpc::InsecureChannelCredentials()));
    workers = std::make_unique<testing::WorkerCalls>(farm.address());
    jobId = farm.client().submit(testing::smallJob("matrix.exr"));
    owner = workers->registered(farm.options.workerToken);
    other = workers->registered(farm.options.workerToken);
    v1::LeaseTaskResponse leased;
    ASSERT_TRUE(workers->lease(owner, owner.workerId, &leased).ok());
    ASSERT_TRUE(leased.has_task());
    task = leased.task();
  }

  Calls jobCalls() {
    return {
        {"SubmitJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::SubmitJobRequest request;
           *request.mutable_spec() = testing::smallJob("intruder.exr");
           v1::SubmitJobResponse response;
           return jobs->SubmitJob(&context, request, &response);
         }},
        {"GetJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::GetJobRequest request;
           request.set_job_id(jobId);
           v1::GetJobResponse response;
           return jobs->GetJob(&context, request, &response);
         }},
        {"ListJobs",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::ListJobsRequest request;
           v1::ListJobsResponse response;
           return jobs->ListJobs(&context, request, &response);
         }},
        {"CancelJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::CancelJobRequest request;
           request.set_job_id(jobId);
           v1::CancelJobResponse response;
           return jobs->CancelJob(&context, request, &response);
         }},
        {"WatchJob (stream)",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::WatchJobRequest request;
           request.set_job_id(jobId);
           auto reader = jobs->WatchJob(&context, request);
           v1::WatchJobResponse event;
           // An event would mean it was served: stop there, Finish then says CANCELLED.
           if (reader->Read(&event)) context.TryCancel();
           return reader->Finish();
         }},
        {"RetryJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::RetryJobRequest request;
           request.set_job_id(jobId);
           v1::RetryJobResponse response;
           return jobs->RetryJob(&context, request, &response);
         }},
        {"PauseJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::PauseJobRequest request;
           request.set_job_id(jobId);
           v1::PauseJobResponse response;
           return jobs->PauseJob(&context, request, &response);
         }},
        {"ResumeJob",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::ResumeJobRequest request;
           request.set_job_id(jobId);
           v1::ResumeJobResponse response;
           return jobs->ResumeJob(&context, request, &response);
         }},
        {"Requeue",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::RequeueRequest request;
           request.set_job_id(jobId);
           request.set_frame(1);
           v1::RequeueResponse response;
           return jobs->Requeue(&context, request, &response);
         }},
        {"SetPriority",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::SetPriorityRequest request;
           request.set_job_id(jobId);
           request.set_priority(50);
           v1::SetPriorityResponse response;
           return jobs->SetPriority(&context, request, &response);
         }},
        {"ListTasks",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::ListTasksRequest request;
           request.set_job_id(jobId);
           v1::ListTasksResponse response;
           return jobs->ListTasks(&context, request, &response);
         }},
        {"ListWorkers",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::ListWorkersResponse response;
           return jobs->ListWorkers(&context, v1::ListWorkersRequest(), &response);
         }},
        {"ListOutputs",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::ListOutputsRequest request;
           request.set_job_id(jobId);
           v1::ListOutputsResponse response;
           return jobs->ListOutputs(&context, request, &response);
         }},
        {"FetchOutput (stream)",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::FetchOutputRequest request;
           request.set_job_id(jobId);
           request.set_path("matrix.exr");
           auto reader = jobs->FetchOutput(&context, request);
           v1::FetchOutputResponse chunk;
           if (reader->Read(&chunk)) context.TryCancel();
           return reader->Finish();
         }},
        {"FindMissingAssets",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::FindMissingAssetsRequest request;
           request.add_content_hashes(std::string(64, 'a'));
           v1::FindMissingAssetsResponse response;
           return jobs->FindMissingAssets(&context, request, &response);
         }},
        {"UploadAsset (stream)",
         [&](const Caller& c, const std::string&) {
           grpc::ClientContext context;
           testing::prepare(context, c);
           v1::UploadAssetResponse response;
           auto writer = jobs->UploadAsset(&context, &response);
           v1::UploadAssetRequest message;
           message.set_content_hash(contentHash("intruder"));
           message.set_total_bytes(8);
           message.set_chunk("intruder");
           writer->Write(message);
           writer->WritesDone();
           return writer->Finish();
         }},
    };
  }

  Calls workerCalls() {
    return {
        {"RegisterWorker",
         [&](const Caller& c, const std::string&) {
           v1::RegisterWorkerResponse response;
           return workers->registerWorker(c, &response);
         }},
        {"LeaseTask",
         [&](const Caller& c, const std::string& id) {
           v1::LeaseTaskResponse response;
           return workers->lease(c, id, &response, 0);
         }},
        {"Heartbeat",
         [&](const Caller& c, const std::string& id) {
           v1::HeartbeatResponse response;
           return workers->heartbeat(c, id, task.lease_id(), &response);
         }},
        {"UploadResult (stream)",
         [&](const Caller& c, const std::string&) {
           return workers->upload(c, task.lease_id(), testing::patternTileExr(task));
         }},
        {"FailTask", [&](const Caller& c,
                         const std::string& id) { return workers->fail(c, id, task.lease_id()); }},
        {"GetAsset (stream)",
         [&](const Caller& c, const std::string& id) {
           return workers->getAsset(c, id, task.scene_hash());
         }},
    };
  }

  // Nothing any refused call could have changed has changed.
  void expectNothingChanged() {
    const v1::JobStatus status = farm.client().status(jobId);
    EXPECT_NE(status.state(), v1::JOB_CANCELLED);
    EXPECT_NE(status.state(), v1::JOB_PAUSED);
    EXPECT_EQ(status.priority(), 1u);
    EXPECT_EQ(status.tiles_done(), 0u);
    EXPECT_EQ(status.tasks_running(), 1u);
    EXPECT_EQ(farm.client().list(true).size(), 1u);
    EXPECT_FALSE(farm.master->core().assetStore().has(contentHash("intruder")));
  }

  testing::FarmHarness farm;
  std::unique_ptr<v1::JobService::Stub> jobs;
  std::unique_ptr<testing::WorkerCalls> workers;
  std::string jobId;
  Caller owner, other;
  v1::TaskAssignment task;
};

TEST_F(AuthMatrix, TheMatrixCoversEveryRpc) {
  EXPECT_EQ(static_cast<int>(jobCalls().size()), methodCount("JobService"));
  EXPECT_EQ(static_cast<int>(workerCalls().size()), methodCount("TaskService"));
}

TEST_F(AuthMatrix, EveryRpcRefusesCallersWithoutTheRightToken) {
  const Caller noToken{std::nullopt, owner.workerId, owner.sessionKey};
  const Caller wrongToken{std::string("not-the-token"), owner.workerId, owner.sessionKey};
  // The other role's token, even with a valid worker session.
  const Caller workerOnJobs{farm.options.workerToken, owner.workerId, owner.sessionKey};
  const Caller clientOnWorkers{farm.options.clientToken, owner.workerId, owner.sessionKey};
  int checked = 0;
  for (const auto& [calls, otherRole] :
       {std::pair{jobCalls(), workerOnJobs}, std::pair{workerCalls(), clientOnWorkers}}) {
    for (const auto& [name, call] : calls) {
      for (const auto& [what, caller] :
           std::vector<std::pair<std::string, Caller>>{{"no token", noToken},
                                                       {"a wrong token", wrongToken},
                                                       {"the other role's token", otherRole}}) {
        const grpc::Status status = call(caller, owner.workerId);
        EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
            << name << " with " << what << ": " << status.error_message();
        EXPECT_FALSE(status.error_message().empty()) << name << " with " << what;
        // No answer echoes a token.
        for (const std::string& token :
             {farm.options.workerToken, farm.options.clientToken, std::string("not-the-token")})
          EXPECT_EQ(status.error_message().find(token), std::string::npos) << name;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, (methodCount("JobService") + methodCount("TaskService")) * 3);
  expectNothingChanged();
}

TEST_F(AuthMatrix, EveryWorkerRpcRefusesAWorkerIdThatIsNotTheCallers) {
  // Three ways of not being the owner: another registered worker naming the owner in the
  // request (or acting on the owner's lease), the owner's id in the metadata with another's key,
  // and the worker token with no session at all.
  const Caller spoofed{farm.options.workerToken, owner.workerId, other.sessionKey};
  const Caller sessionless{farm.options.workerToken, "", ""};
  int checked = 0;
  for (const auto& [name, call] : workerCalls()) {
    if (name == "RegisterWorker") continue;  // it has no worker id yet: it hands one out
    for (const auto& [what, caller, claimed] :
         std::vector<std::tuple<std::string, Caller, std::string>>{
             {"another worker", other, owner.workerId},
             {"a spoofed session", spoofed, owner.workerId},
             {"no session", sessionless, owner.workerId}}) {
      const grpc::Status status = call(caller, claimed);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED)
          << name << " as " << what << ": " << status.error_message();
      EXPECT_FALSE(status.error_message().empty()) << name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, (methodCount("TaskService") - 1) * 3);
  // The other worker naming itself still cannot touch the owner's lease or its job's blobs.
  EXPECT_EQ(workers->fail(other, other.workerId, task.lease_id()).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(workers->getAsset(other, other.workerId, task.scene_hash()).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  v1::HeartbeatResponse beat;
  ASSERT_TRUE(workers->heartbeat(other, other.workerId, task.lease_id(), &beat).ok());
  ASSERT_EQ(beat.stop_lease_ids_size(), 1) << "another worker's lease must not be extended";
  EXPECT_EQ(beat.stop_lease_ids(0), task.lease_id());
  expectNothingChanged();
  // The owner, with its own session, still holds the lease and delivers the tile.
  std::string scene;
  EXPECT_TRUE(workers->getAsset(owner, owner.workerId, task.scene_hash(), &scene).ok());
  EXPECT_FALSE(scene.empty());
  const grpc::Status delivered =
      workers->upload(owner, task.lease_id(), testing::patternTileExr(task));
  EXPECT_TRUE(delivered.ok()) << delivered.error_message();
  EXPECT_EQ(farm.client().status(jobId).tiles_done(), 1u);
}

}  // namespace
}  // namespace tessera::node
