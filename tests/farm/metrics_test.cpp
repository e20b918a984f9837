// The master's Prometheus /metrics. Over loopback: a job driven by hand through the worker API
// (one failed attempt, tiles of known size), an asset uploaded and the frames fetched, then the
// endpoint scraped with and without the client token and the exposition parsed and checked
// against what was done. On a MasterCore with a ManualClock: a lease forced to expire and a task
// failed out of attempts move each counter by exactly one.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include "farm_fixture.h"
#include "http_get.h"
#include "node/common/content_hash.h"
#include "node/master/metrics_text.h"
#include "prometheus_text.h"
#include "scheduler/manual_clock.h"
#include "worker_calls.h"

namespace tessera::node {
namespace {

using testing::Exposition;
using testing::parseExposition;

std::string tasks(const std::string& kind, const std::string& state) {
  return "tessera_tasks{kind=\"" + kind + "\",state=\"" + state + "\"}";
}
std::string byState(const std::string& metric, const std::string& state) {
  return metric + "{state=\"" + state + "\"}";
}

TEST(Metrics, ScrapedOverLoopbackTheyCountWhatWasDoneAndNeedTheClientToken) {
  testing::FarmHarness farm("metrics");
  farm.options.metricsListen = "127.0.0.1:0";
  farm.startMaster();
  const int port = farm.master->metricsPort();
  ASSERT_GT(port, 0);
  auto client = farm.client();

  std::string asset(70'000, '\0');
  for (size_t i = 0; i < asset.size(); ++i) asset[i] = static_cast<char>(i * 31 % 251);
  const auto assetFile = farm.root / "asset.bin";
  std::ofstream(assetFile, std::ios::binary) << asset;
  client.uploadAsset(contentHash(asset), assetFile, asset.size());

  const std::string id = client.submit(testing::smallJob("metrics/shot.####.exr", 2));
  const uint64_t tilesTotal = client.status(id).tiles_total();
  ASSERT_GT(tilesTotal, 1u);
  testing::WorkerCalls calls(farm.address());
  const testing::Caller worker = calls.registered(farm.options.workerToken);
  uint64_t tileBytes = 0;
  uint64_t uploaded = 0;
  bool failedOne = false;
  for (int leases = 0; uploaded < tilesTotal && leases < 200; ++leases) {
    v1::LeaseTaskResponse leased;
    ASSERT_TRUE(calls.lease(worker, worker.workerId, &leased, 500).ok());
    if (!leased.has_task()) continue;
    const std::string leaseId = leased.task().lease_id();
    if (!failedOne) {  // one failed attempt: retried after its backoff
      ASSERT_TRUE(calls.fail(worker, worker.workerId, leaseId).ok());
      failedOne = true;
      continue;
    }
    const std::string bytes = testing::patternTileExr(leased.task());
    const grpc::Status status = calls.upload(worker, leaseId, bytes);
    ASSERT_TRUE(status.ok()) << status.error_message();
    tileBytes += bytes.size();
    ++uploaded;
  }
  const v1::JobStatus status = farm.waitForJob(id);
  ASSERT_EQ(status.state(), v1::JOB_DONE);
  uint64_t fetched = 0, filesBytes = 0;
  for (const auto& file : client.listOutputs(id)) {
    filesBytes += file.size();
    client.fetchOutput(id, file.path(), 0,
                       [&](const std::string& chunk) { fetched += chunk.size(); });
  }
  ASSERT_EQ(fetched, filesBytes);
  ASSERT_GT(fetched, 0u);

  for (const std::string& wrong :
       {std::string(), std::string("Bearer wrong-token"), "Bearer " + farm.options.workerToken,
        "Bearer " + farm.options.clientToken + "x", "Basic " + farm.options.clientToken,
        farm.options.clientToken}) {
    const testing::HttpReply refused = testing::httpGet(port, "/metrics", wrong);
    EXPECT_EQ(refused.status, 401) << "Authorization: " << wrong;
    EXPECT_NE(refused.headers.find("WWW-Authenticate: Bearer"), std::string::npos);
    EXPECT_EQ(refused.body.find("tessera_"), std::string::npos) << "no metric without the token";
  }
  const testing::HttpReply reply =
      testing::httpGet(port, "/metrics", "Bearer " + farm.options.clientToken);
  ASSERT_EQ(reply.status, 200);
  EXPECT_NE(reply.headers.find("Content-Type: text/plain; version=0.0.4"), std::string::npos);
  const Exposition metrics = parseExposition(reply.body);

  EXPECT_EQ(metrics.types.at("tessera_tiles_accepted_total"), "counter");
  EXPECT_EQ(metrics.types.at("tessera_tasks"), "gauge");
  EXPECT_EQ(metrics.types.at("tessera_frame_assembly_seconds"), "histogram");
  EXPECT_EQ(metrics.at("tessera_tiles_accepted_total"), static_cast<double>(tilesTotal));
  EXPECT_EQ(metrics.at(byState("tessera_jobs", "done")), 1);
  for (const char* state : {"queued", "running", "failed", "cancelled", "paused"})
    EXPECT_EQ(metrics.at(byState("tessera_jobs", state)), 0) << state;
  EXPECT_EQ(metrics.at(tasks("tile", "done")), static_cast<double>(tilesTotal));
  EXPECT_EQ(metrics.at(tasks("assembly", "done")), 2);
  for (const char* state : {"waiting", "queued", "leased", "failed"}) {
    EXPECT_EQ(metrics.at(tasks("tile", state)), 0) << state;
    EXPECT_EQ(metrics.at(tasks("assembly", state)), 0) << state;
  }
  EXPECT_EQ(metrics.at(byState("tessera_workers", "idle")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "busy")), 0);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "lost")), 0);
  EXPECT_EQ(metrics.at("tessera_task_failed_attempts_total"), 1);
  EXPECT_EQ(metrics.at("tessera_task_retries_total"), 1);
  EXPECT_EQ(metrics.at("tessera_tasks_failed_total"), 0);
  EXPECT_EQ(metrics.at("tessera_lease_expiries_total"), 0);
  EXPECT_EQ(metrics.at("tessera_uploaded_bytes_total{kind=\"tile\"}"),
            static_cast<double>(tileBytes));
  EXPECT_EQ(metrics.at("tessera_uploaded_bytes_total{kind=\"asset\"}"),
            static_cast<double>(asset.size()));
  EXPECT_EQ(metrics.at("tessera_fetched_bytes_total"), static_cast<double>(fetched));
  // Two frames assembled, each observed once (parseExposition checked the buckets add up).
  EXPECT_EQ(metrics.at("tessera_frame_assembly_seconds_count"), 2);
  EXPECT_GT(metrics.at("tessera_frame_assembly_seconds_sum"), 0);
}

TEST(Metrics, NoAuthServesWithoutAToken) {
  testing::FarmHarness farm("metrics-open");
  farm.options.metricsListen = "127.0.0.1:0";
  farm.options.metricsNoAuth = true;
  farm.startMaster();
  const testing::HttpReply reply = testing::httpGet(farm.master->metricsPort(), "/metrics", "");
  ASSERT_EQ(reply.status, 200);
  const Exposition metrics = parseExposition(reply.body);
  EXPECT_EQ(metrics.at("tessera_tiles_accepted_total"), 0);
  EXPECT_EQ(metrics.at(byState("tessera_jobs", "queued")), 0);
  EXPECT_EQ(metrics.at("tessera_frame_assembly_seconds_count"), 0);
}

TEST(Metrics, OffByDefault) {
  testing::FarmHarness farm("metrics-off");
  farm.startMaster();
  EXPECT_EQ(farm.master->metricsPort(), 0);
}

TEST(Metrics, AnExpiredLeaseAndATaskOutOfAttemptsCountExactlyOnce) {
  const auto root = testing::scratch("core");
  MasterOptions options;
  options.dataDirectory = root / "data";
  options.outputRoot = root / "out";
  options.assetRoot = root / "assets";
  std::filesystem::create_directories(options.assetRoot);
  options.scheduling.leaseDurationMs = 10'000;
  scheduler::ManualClock clock;
  MasterCore core(options, clock);
  v1::JobSpec spec = testing::smallJob("expire.exr");
  spec.set_max_attempts(2);
  const std::string id = core.submit(spec);
  const double tiles = static_cast<double>(core.scheduler().status(id).tiles_total());
  const std::string slow = core.registerWorker(v1::RegisterWorkerRequest{});
  const std::string other = core.registerWorker(v1::RegisterWorkerRequest{});

  const auto first = core.scheduler().lease(slow);
  ASSERT_TRUE(first);
  Exposition metrics = parseExposition(metricsText(core));
  EXPECT_EQ(metrics.at(tasks("tile", "leased")), 1);
  EXPECT_EQ(metrics.at(tasks("tile", "queued")), tiles - 1);
  EXPECT_EQ(metrics.at(tasks("assembly", "waiting")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_jobs", "running")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "busy")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "idle")), 1);
  EXPECT_EQ(metrics.at("tessera_lease_expiries_total"), 0);

  // The slow worker goes silent past its lease; the other one keeps calling.
  clock.advanceMs(options.scheduling.leaseDurationMs + 1);
  core.scheduler().expireLeases();
  core.workers().contact(other, clock.nowMs());
  metrics = parseExposition(metricsText(core));
  EXPECT_EQ(metrics.at("tessera_lease_expiries_total"), 1);
  EXPECT_EQ(metrics.at("tessera_task_failed_attempts_total"), 1);
  EXPECT_EQ(metrics.at("tessera_task_retries_total"), 1);
  EXPECT_EQ(metrics.at("tessera_tasks_failed_total"), 0);
  EXPECT_EQ(metrics.at(tasks("tile", "leased")), 0);
  EXPECT_EQ(metrics.at(tasks("tile", "queued")), tiles);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "lost")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "idle")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_workers", "busy")), 0);

  // The retried tile goes first; failing it uses its second and last attempt.
  const auto second = core.scheduler().lease(other);
  ASSERT_TRUE(second);
  ASSERT_EQ(second->task.id, first->task.id);
  EXPECT_FALSE(core.scheduler().fail(second->lease.id, "test failure"));
  metrics = parseExposition(metricsText(core));
  EXPECT_EQ(metrics.at("tessera_lease_expiries_total"), 1);
  EXPECT_EQ(metrics.at("tessera_task_failed_attempts_total"), 2);
  EXPECT_EQ(metrics.at("tessera_task_retries_total"), 1);
  EXPECT_EQ(metrics.at("tessera_tasks_failed_total"), 1);
  EXPECT_EQ(metrics.at(tasks("tile", "failed")), 1);
  // The job failed: its other tiles will not run, so they are no longer queued.
  EXPECT_EQ(metrics.at(tasks("tile", "queued")), 0);
  EXPECT_EQ(metrics.at(tasks("assembly", "waiting")), 0);
  EXPECT_EQ(metrics.at(byState("tessera_jobs", "failed")), 1);
  EXPECT_EQ(metrics.at(byState("tessera_jobs", "running")), 0);
  EXPECT_EQ(metrics.at("tessera_tiles_accepted_total"), 0);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace tessera::node
