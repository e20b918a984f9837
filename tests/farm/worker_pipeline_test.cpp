// A worker sends each tile while the next one renders, so its render threads do not wait out an
// upload; at most one tile waits to be sent, and a refusal of the worker token met while
// sending still ends the worker.
#include <gtest/gtest.h>

#include <condition_variable>

#include "farm_fixture.h"
#include "scripted_master.h"

namespace tessera::node {
namespace {

using testing::runWorkerAgainst;
using testing::ScriptedMaster;

// The pattern, and a way to wait until a number of renders have begun.
class CountingBackend final : public TileBackend {
 public:
  ImageBuffer render(const std::string& hash, const v1::Scene& scene,
                     const std::filesystem::path& root, int frame, PixelRect rect,
                     const std::atomic<bool>& cancel, RenderStats& stats) override {
    {
      std::lock_guard lock(mutex_);
      ++begun_;
    }
    changed_.notify_all();
    return pattern_.render(hash, scene, root, frame, rect, cancel, stats);
  }

  // Whether `count` renders have begun within `limit`.
  bool waitForRenders(int count, std::chrono::milliseconds limit) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, limit, [&] { return begun_ >= count; });
  }
  int begun() {
    std::lock_guard lock(mutex_);
    return begun_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int begun_ = 0;
  testing::PatternBackend pattern_;
};

TEST(WorkerPipeline, TheNextTileRendersWhileTheLastIsSent) {
  ScriptedMaster master;
  master.tasks = 2;
  auto backend = std::make_shared<CountingBackend>();
  // The first tile's upload is answered only once the second tile's render has begun (or after
  // 10 s): a worker that renders only after each upload is answered sees that wait in full.
  std::atomic<bool> overlapped{false};
  master.beforeUploadAnswer = [&](const std::string& leaseId) {
    if (leaseId == "l-1") overlapped = backend->waitForRenders(2, std::chrono::seconds(10));
  };
  runWorkerAgainst(master, backend, [&] {
    std::lock_guard lock(master.mutex);
    return master.acceptedLeases.size() == 2;
  });
  EXPECT_TRUE(overlapped);
  std::lock_guard lock(master.mutex);
  EXPECT_EQ(master.acceptedLeases, (std::vector<std::string>{"l-1", "l-2"}));
  EXPECT_TRUE(master.failedLeases.empty());
}

TEST(WorkerPipeline, AtMostOneTileWaitsToBeSent) {
  ScriptedMaster master;
  master.tasks = 3;
  auto backend = std::make_shared<CountingBackend>();
  // While the first upload is held, the second tile renders; the third must wait for the
  // first upload to end, however long that takes (here: 300 ms after the second render).
  std::atomic<int> rendersWhileHeld{-1};
  master.beforeUploadAnswer = [&](const std::string& leaseId) {
    if (leaseId != "l-1") return;
    backend->waitForRenders(2, std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rendersWhileHeld = backend->begun();
  };
  runWorkerAgainst(master, backend, [&] {
    std::lock_guard lock(master.mutex);
    return master.acceptedLeases.size() == 3;
  });
  EXPECT_EQ(rendersWhileHeld, 2);
  std::lock_guard lock(master.mutex);
  EXPECT_EQ(master.acceptedLeases, (std::vector<std::string>{"l-1", "l-2", "l-3"}));
}

TEST(WorkerPipeline, ARefusedTokenWhileSendingEndsTheWorker) {
  ScriptedMaster master;
  master.uploadAnswers = {grpc::StatusCode::UNAUTHENTICATED};
  // Nothing more to lease after the one tile: the refusal must end the worker by itself.
  const int code =
      runWorkerAgainst(master, std::make_shared<CountingBackend>(), [] { return false; });
  EXPECT_EQ(code, 2);
  std::lock_guard lock(master.mutex);
  EXPECT_EQ(master.uploads, 1);
  EXPECT_TRUE(master.failedLeases.empty());
}

}  // namespace
}  // namespace tessera::node
