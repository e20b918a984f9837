// Workers and clients facing a master that is slow, refuses or is gone: uploads are sent again
// when the failure is transient, an INTERNAL refusal hands the task back at once, heartbeats
// keep their rhythm after a pause, and client calls end instead of hanging.
#include <gtest/gtest.h>

#include <condition_variable>
#include <future>

#include "farm_fixture.h"
#include "node/worker/retry_pause.h"
#include "scripted_master.h"

namespace tessera::node {
namespace {

using testing::ScriptedMaster;

// Renders the pattern after a pause, so that heartbeats run meanwhile.
class SlowBackend final : public TileBackend {
 public:
  explicit SlowBackend(std::chrono::milliseconds pause) : pause_(pause) {}
  ImageBuffer render(const std::string& hash, const v1::Scene& scene,
                     const std::filesystem::path& root, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    std::this_thread::sleep_for(pause_);
    return pattern_.render(hash, scene, root, frame, rect, cancel, stats);
  }

 private:
  std::chrono::milliseconds pause_;
  testing::PatternBackend pattern_;
};

// Runs one worker, one task at a time, against `master` until `done` holds (bounded), and a
// little longer for anything more it would do; then stops it.
void runWorker(ScriptedMaster& master, std::shared_ptr<TileBackend> backend,
               const std::function<bool()>& done) {
  testing::runWorkerAgainst(master, std::move(backend), done,
                            {.prefetch = false, .linger = std::chrono::milliseconds(300)});
}

TEST(FarmOutage, AnUploadFailingForTheMastersReasonsIsSentAgain) {
  ScriptedMaster master;
  master.uploadAnswers = {grpc::StatusCode::UNAVAILABLE, grpc::StatusCode::RESOURCE_EXHAUSTED};
  runWorker(master, std::make_shared<testing::PatternBackend>(), [&] {
    std::lock_guard lock(master.mutex);
    return master.accepted;
  });
  std::lock_guard lock(master.mutex);
  EXPECT_TRUE(master.accepted);
  EXPECT_EQ(master.uploads, 3);
  EXPECT_TRUE(master.failedLeases.empty());
}

TEST(FarmOutage, AnInternalRefusalHandsTheTaskBackAtOnce) {
  ScriptedMaster master;
  master.uploadAnswers = {grpc::StatusCode::INTERNAL};
  runWorker(master, std::make_shared<testing::PatternBackend>(), [&] {
    std::lock_guard lock(master.mutex);
    return !master.failedLeases.empty();
  });
  std::lock_guard lock(master.mutex);
  EXPECT_EQ(master.uploads, 1);
  EXPECT_EQ(master.failedLeases, std::vector<std::string>{"l-1"});
}

TEST(FarmOutage, HeartbeatsDoNotBurstAfterAPause) {
  ScriptedMaster master;
  master.heartbeatIntervalMs = 200;
  master.firstHeartbeatDelay = std::chrono::milliseconds(1500);  // the master stalls
  runWorker(master, std::make_shared<SlowBackend>(std::chrono::milliseconds(3000)), [&] {
    std::lock_guard lock(master.mutex);
    return master.accepted;
  });
  std::lock_guard lock(master.mutex);
  ASSERT_GE(master.heartbeats.size(), 4u);
  // Beats missed while the first call hung are not made up: consecutive beats stay apart.
  for (size_t i = 1; i < master.heartbeats.size(); ++i)
    EXPECT_GE(master.heartbeats[i] - master.heartbeats[i - 1], std::chrono::milliseconds(60))
        << "beat " << i;
}

TEST(FarmOutage, TheRetryPauseStartsShortAgainAfterASuccess) {
  std::atomic<bool> stop{true};  // sleep() returns at once; only the pause's length matters
  RetryPause pause(std::chrono::milliseconds(100), std::chrono::milliseconds(2000));
  for (int i = 0; i < 10; ++i) pause.sleep(stop);
  EXPECT_EQ(pause.peek(), std::chrono::milliseconds(2000));
  pause.reset();
  EXPECT_EQ(pause.peek(), std::chrono::milliseconds(100));
}

// A JobService that never answers until it is destroyed: a master that is stopped.
class SilentJobService final : public v1::JobService::Service {
 public:
  SilentJobService() {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(this);
    server_ = builder.BuildAndStart();
  }
  ~SilentJobService() override {
    {
      std::lock_guard lock(mutex_);
      released_ = true;
    }
    wake_.notify_all();
    server_->Shutdown(std::chrono::system_clock::now());
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

  grpc::Status GetJob(grpc::ServerContext*, const v1::GetJobRequest*,
                      v1::GetJobResponse*) override {
    return hang();
  }
  grpc::Status ListJobs(grpc::ServerContext*, const v1::ListJobsRequest*,
                        v1::ListJobsResponse*) override {
    return hang();
  }
  grpc::Status CancelJob(grpc::ServerContext*, const v1::CancelJobRequest*,
                         v1::CancelJobResponse*) override {
    return hang();
  }
  grpc::Status RetryJob(grpc::ServerContext*, const v1::RetryJobRequest*,
                        v1::RetryJobResponse*) override {
    return hang();
  }
  grpc::Status WatchJob(grpc::ServerContext*, const v1::WatchJobRequest*,
                        grpc::ServerWriter<v1::WatchJobResponse>*) override {
    return hang();
  }

 private:
  grpc::Status hang() {
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, std::chrono::seconds(60), [&] { return released_; });
    return {grpc::StatusCode::UNAVAILABLE, "released"};
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  bool released_ = false;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
};

TEST(FarmOutage, ClientCallsToAStoppedMasterEndWithDeadlineExceeded) {
  SilentJobService master;
  FarmClient client(master.address(), "t");
  client.setCallTimeout(std::chrono::milliseconds(300));
  auto expectDeadline = [](const char* what, const std::function<void()>& call) {
    try {
      call();
      ADD_FAILURE() << what << " returned";
    } catch (const FarmCallError& error) {
      EXPECT_EQ(error.code, grpc::StatusCode::DEADLINE_EXCEEDED) << what << ": " << error.what();
    }
  };
  expectDeadline("status", [&] { client.status("j-1"); });
  expectDeadline("list", [&] { client.list(true); });
  expectDeadline("cancel", [&] { client.cancel("j-1"); });
  expectDeadline("retry", [&] { client.retry("j-1"); });
  expectDeadline("watch", [&] { client.watch("j-1", 100, nullptr); });
}

}  // namespace
}  // namespace tessera::node
