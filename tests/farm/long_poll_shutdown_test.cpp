// MasterServer::endLongPolls(): a watch of a running job ends with UNAVAILABLE instead of
// streaming on, a lease poll answers without waiting, and the master still answers calls.
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <thread>

#include "farm_fixture.h"
#include "worker_calls.h"

namespace tessera::node::testing {
namespace {

TEST(LongPollShutdown, EndsAWatchOfARunningJobAndKeepsAnsweringCalls) {
  FarmHarness farm;
  farm.startMaster();
  FarmClient client = farm.client();
  const std::string jobId = client.submit(smallJob("shot.#.exr"));

  // No worker: the job stays queued, so this watch would stream keep-alive events forever.
  std::atomic<bool> watching{false};
  std::optional<grpc::StatusCode> watchEnded;
  std::thread watcher([&] {
    try {
      farm.client().watch(jobId, 20, [&](const v1::JobStatus&) { watching = true; });
    } catch (const FarmCallError& error) {
      watchEnded = error.code;
    }
  });
  for (int i = 0; i < 2000 && !watching; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(watching);
  farm.master->endLongPolls();
  watcher.join();
  ASSERT_TRUE(watchEnded.has_value());
  EXPECT_EQ(*watchEnded, grpc::StatusCode::UNAVAILABLE);

  // Calls are still served: a worker registers and leases one of the job's tiles.
  WorkerCalls calls(farm.address());
  const Caller worker = calls.registered(farm.options.workerToken);
  v1::LeaseTaskResponse lease;
  ASSERT_TRUE(calls.lease(worker, worker.workerId, &lease, 10000).ok());
  ASSERT_TRUE(lease.has_task());
  EXPECT_EQ(lease.task().job_id(), jobId);
  EXPECT_EQ(client.status(jobId).state(), v1::JOB_RUNNING);
}

}  // namespace
}  // namespace tessera::node::testing
