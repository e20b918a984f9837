// Faults over real gRPC: refused uploads, a worker that dies holding a lease, a master restart.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "farm_fixture.h"
#include "node/common/call_auth.h"
#include "renderer/image_io/exr_memory.h"
#include "tessera/v1/farm.grpc.pb.h"
#include "tests/support/oversized_exr.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;

// A worker driven by hand through the raw TaskService API.
class RawWorker {
 public:
  explicit RawWorker(FarmHarness& farm)
      : farm_(farm),
        stub_(v1::TaskService::NewStub(
            grpc::CreateChannel(farm.address(), grpc::InsecureChannelCredentials()))) {
    grpc::ClientContext context;
    addCallToken(context, farm.options.workerToken);
    v1::RegisterWorkerRequest request;
    request.set_hostname("raw");
    v1::RegisterWorkerResponse response;
    EXPECT_TRUE(stub_->RegisterWorker(&context, request, &response).ok());
    id_ = response.worker_id();
    key_ = response.session_key();
  }

  v1::TaskAssignment lease() {
    grpc::ClientContext context;
    addCallToken(context, farm_.options.workerToken);
    addWorkerSession(context, id_, key_);
    v1::LeaseTaskRequest request;
    request.set_worker_id(id_);
    request.set_wait_ms(5000);
    v1::LeaseTaskResponse response;
    EXPECT_TRUE(stub_->LeaseTask(&context, request, &response).ok());
    EXPECT_TRUE(response.has_task());
    return response.task();
  }

  grpc::Status upload(const std::string& leaseId, const std::string& bytes, size_t chunk = 4096) {
    grpc::ClientContext context;
    addCallToken(context, farm_.options.workerToken);
    addWorkerSession(context, id_, key_);
    v1::UploadResultResponse response;
    auto writer = stub_->UploadResult(&context, &response);
    v1::UploadResultRequest message;
    message.set_lease_id(leaseId);
    message.set_total_bytes(bytes.size());
    for (size_t offset = 0; offset < bytes.size(); offset += chunk) {
      message.set_chunk(bytes.substr(offset, chunk));
      if (!writer->Write(message)) break;
      message.Clear();
    }
    writer->WritesDone();
    return writer->Finish();
  }

 private:
  FarmHarness& farm_;
  std::unique_ptr<v1::TaskService::Stub> stub_;
  std::string id_;
  std::string key_;
};

ImageBuffer patternTile(const v1::TaskAssignment& task, int width, int height,
                        std::vector<std::string> channels) {
  ImageBuffer tile(width, height, std::move(channels));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (size_t c = 0; c < tile.channelCount(); ++c)
        tile.at(x, y, c) = testing::patternValue(task.frame(), task.x0() + x, task.y0() + y, c);
  return tile;
}

std::string goodTile(const v1::TaskAssignment& task) {
  return encodeExr(
             patternTile(task, task.x1() - task.x0(), task.y1() - task.y0(), {"R", "G", "B", "A"}),
             {task.x0(), task.y0()})
      .bytes;
}

size_t spooledTiles(const FarmHarness& farm) {
  size_t count = 0;
  const auto spool = farm.options.dataDirectory / "spool";
  if (!std::filesystem::exists(spool)) return 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(spool))
    if (entry.is_regular_file()) ++count;
  return count;
}

TEST(FarmFaults, BadResultsAreRefusedWithAClearStatusAndTheTaskIsRequeued) {
  FarmHarness farm;
  farm.options.scheduling.backoffBaseMs = 1;
  farm.options.scheduling.blocklistAfterFailures = 10;  // one worker sends every bad tile
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("bad.exr"));
  RawWorker worker(farm);

  struct Case {
    std::string name;
    std::function<std::string(const v1::TaskAssignment&)> bytes;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"wrong size",
       [](const v1::TaskAssignment& task) {
         return encodeExr(patternTile(task, 16, 16, {"R", "G", "B", "A"}), {task.x0(), task.y0()})
             .bytes;
       },
       "EXR tile: dataWindow: ("},
      {"wrong channels",
       [](const v1::TaskAssignment& task) {
         return encodeExr(patternTile(task, 32, 32, {"R", "G", "B"}), {task.x0(), task.y0()}).bytes;
       },
       "expected [R, G, B, A]"},
      {"header claiming a huge image",
       [](const v1::TaskAssignment&) { return tessera::testing::oversizedExr(4096, 4096); },
       "EXR tile: dataWindow: (0, 0) - (4095, 4095)"},
      {"corrupt",
       [](const v1::TaskAssignment& task) {
         std::string bytes = goodTile(task);
         bytes[bytes.size() - 100] ^= 0x21;
         return bytes;
       },
       "is refused: EXR tile: "},
  };
  for (size_t accepted = 0; accepted < cases.size(); ++accepted) {
    const Case& bad = cases[accepted];
    const v1::TaskAssignment task = worker.lease();
    const grpc::Status status = worker.upload(task.lease_id(), bad.bytes(task));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad.name;
    EXPECT_NE(status.error_message().find(bad.message), std::string::npos)
        << bad.name << ": " << status.error_message();
    // The lease is spent; nothing was written; the task comes back to the queue.
    EXPECT_EQ(worker.upload(task.lease_id(), goodTile(task)).error_code(),
              grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_EQ(spooledTiles(farm), accepted) << bad.name;
    EXPECT_EQ(farm.client().status(id).tiles_done(), accepted);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past the 1 ms backoff
    const v1::TaskAssignment again = worker.lease();
    EXPECT_EQ(again.task_id(), task.task_id()) << bad.name << ": the retry goes first";
    EXPECT_TRUE(worker.upload(again.lease_id(), goodTile(again)).ok());
  }
  // A lease that never existed.
  const grpc::Status stale = worker.upload("l-999-0000000000000000", "whatever");
  EXPECT_EQ(stale.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(stale.error_message().find("unknown"), std::string::npos);
  EXPECT_EQ(farm.client().status(id).tiles_done(), 4u);
  EXPECT_FALSE(std::filesystem::exists(farm.options.outputRoot / "bad.exr"));
}

TEST(FarmFaults, ResultAfterTheLeaseExpiredIsRefused) {
  FarmHarness farm;
  farm.options.scheduling.leaseDurationMs = 200;
  farm.startMaster();
  farm.client().submit(testing::smallJob("late.exr"));
  RawWorker worker(farm);
  const v1::TaskAssignment task = worker.lease();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // no heartbeat: it lapses
  const grpc::Status status = worker.upload(task.lease_id(), goodTile(task));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(status.error_message().find("expired"), std::string::npos) << status.error_message();
  EXPECT_EQ(spooledTiles(farm), 0u);
}

TEST(FarmFaults, JobCompletesIdenticallyWhenAWorkerDiesHoldingALease) {
  std::string reference;
  {
    FarmHarness farm("reference");
    farm.startMaster();
    farm.startWorkers(2, std::make_shared<PatternBackend>());
    const std::string id = farm.client().submit(testing::smallJob("f.exr"));
    ASSERT_EQ(farm.waitForJob(id).state(), v1::JOB_DONE);
    reference = testing::fileBytes(farm.options.outputRoot / "f.exr");
  }
  FarmHarness farm("faulty");
  farm.options.scheduling.leaseDurationMs = 500;
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("f.exr"));
  // This "worker" takes a task and is never heard from again, as after SIGKILL.
  RawWorker doomed(farm);
  const v1::TaskAssignment lost = doomed.lease();
  farm.startWorkers(2, std::make_shared<PatternBackend>());
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(testing::fileBytes(farm.options.outputRoot / "f.exr"), reference);
  EXPECT_EQ(doomed.upload(lost.lease_id(), goodTile(lost)).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(FarmFaults, RestartedMasterFinishesTheJobWithoutRedoingFinishedTiles) {
  std::string reference;
  {
    FarmHarness farm("reference");
    farm.startMaster();
    farm.startWorkers(1, std::make_shared<PatternBackend>());
    const std::string id = farm.client().submit(testing::smallJob("r.####.exr", 3));
    ASSERT_EQ(farm.waitForJob(id).state(), v1::JOB_DONE);
    reference = testing::fileBytes(farm.options.outputRoot / "r.0003.exr");
  }
  FarmHarness farm("restart");
  farm.startMaster();
  const std::string id = farm.client().submit(testing::smallJob("r.####.exr", 3));
  // Finish 20 of 36 tiles by hand, then take the master down.
  {
    RawWorker worker(farm);
    for (int i = 0; i < 20; ++i) {
      const auto task = worker.lease();
      ASSERT_TRUE(worker.upload(task.lease_id(), goodTile(task)).ok());
    }
  }
  farm.master.reset();
  farm.startMaster();
  EXPECT_EQ(farm.client().status(id).tiles_done(), 20u);
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(2, backend);
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(backend->renders.load(), 16) << "finished tiles were rendered again";
  EXPECT_EQ(testing::fileBytes(farm.options.outputRoot / "r.0003.exr"), reference);
  EXPECT_EQ(done.outputs_size(), 3);
}

}  // namespace
}  // namespace tessera::node
