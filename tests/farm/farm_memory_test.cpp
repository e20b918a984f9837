// Memory the master holds stays bounded: uploads share a byte budget, job lists come in pages.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "farm_fixture.h"
#include "node/common/blob_store.h"
#include "node/common/call_auth.h"
#include "node/common/content_hash.h"
#include "node/master/byte_budget.h"
#include "renderer/image_io/exr_memory.h"
#include "scheduler/manual_clock.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;

TEST(FarmMemory, TheByteBudgetNeverHoldsMoreThanItsCapacity) {
  ByteBudget budget(1000);
  std::atomic<uint64_t> held{0}, most{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 200; ++i) {
        const uint64_t bytes = 100 + 50 * ((t + i) % 7);
        ASSERT_TRUE(budget.acquire(bytes, std::chrono::seconds(30)));
        const uint64_t now = held += bytes;
        uint64_t seen = most;
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        held -= bytes;
        budget.release(bytes);
      }
    });
  for (auto& thread : threads) thread.join();
  EXPECT_LE(most.load(), 1000u);
  EXPECT_LE(budget.peak(), 1000u);
  EXPECT_FALSE(budget.acquire(1001, std::chrono::milliseconds(0)));
  EXPECT_TRUE(budget.acquire(1000, std::chrono::milliseconds(0)));
  EXPECT_FALSE(budget.acquire(1, std::chrono::milliseconds(10)));  // full: no room in time
}

TEST(FarmMemory, ConcurrentUploadsStayWithinTheBudgetAndAllArrive) {
  FarmHarness farm;
  ImageBuffer tile(32, 32, {"R", "G", "B", "A"});
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (size_t c = 0; c < 4; ++c) tile.at(x, y, c) = testing::patternValue(1, x, y, c);
  const uint64_t tileBytes = encodeExr(tile, {0, 0}).bytes.size();
  // Room for a few tiles (whatever encoding the worker picks), not for six at once.
  farm.options.limits.maxInFlightUploadBytes = tileBytes * 4;
  farm.startMaster();
  farm.startWorkers(6, std::make_shared<testing::PatternBackend>());
  const std::string id = farm.client().submit(testing::smallJob("budget/shot.####.exr", 3));
  const v1::JobStatus done = farm.waitForJob(id);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(done.tiles_done(), 36u);
  EXPECT_LE(farm.master->core().uploadBudget().peak(), farm.options.limits.maxInFlightUploadBytes);
  EXPECT_GT(farm.master->core().uploadBudget().peak(), 0u);
}

TEST(FarmMemory, ListJobsIsPaged) {
  FarmHarness farm;
  farm.options.limits.maxJobsPerPage = 3;
  farm.startMaster();
  auto client = farm.client();
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i)
    ids.push_back(client.submit(testing::smallJob(fmt::format("{}.exr", i))));
  std::vector<std::string> listed;
  for (const auto& status : client.list(true)) listed.push_back(status.job_id());
  EXPECT_EQ(listed, ids);
  auto stub = v1::JobService::NewStub(
      grpc::CreateChannel(farm.address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  addCallToken(context, farm.options.clientToken);
  v1::ListJobsRequest request;
  request.set_page_size(100);
  v1::ListJobsResponse response;
  ASSERT_TRUE(stub->ListJobs(&context, request, &response).ok());
  EXPECT_EQ(response.jobs_size(), 3);
  EXPECT_FALSE(response.next_page_token().empty());
  grpc::ClientContext bad;
  addCallToken(bad, farm.options.clientToken);
  request.set_page_token("not-a-token");
  EXPECT_EQ(stub->ListJobs(&bad, request, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(FarmMemory, AnAssetIsServedInPiecesAndAnEditAfterSubmissionIsCaught) {
  const auto root = testing::scratch("assets");
  std::string bytes(5 * (1 << 20) + 123, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 2654435761u >> 13);
  std::ofstream(root / "big.png", std::ios::binary) << bytes;
  const std::string hash = contentHash(bytes);
  BlobStore blobs;
  blobs.addFile(hash, root, "big.png");
  std::string received;
  size_t pieces = 0, largest = 0;
  auto collect = [&](std::string_view piece, uint64_t total) {
    EXPECT_EQ(total, bytes.size());
    received.append(piece);
    largest = std::max(largest, piece.size());
    ++pieces;
    return true;
  };
  EXPECT_EQ(blobs.stream(hash, 1 << 20, collect), BlobStore::Streamed::Sent);
  EXPECT_EQ(received, bytes);
  EXPECT_EQ(pieces, 6u);
  EXPECT_LE(largest, size_t{1} << 20);
  // Edited in place after the job was planned: what went out is flagged, not served as good.
  bytes[3 << 20] ^= 1;
  std::ofstream(root / "big.png", std::ios::binary | std::ios::trunc) << bytes;
  received.clear();
  EXPECT_EQ(blobs.stream(hash, 1 << 20, collect), BlobStore::Streamed::Changed);
  EXPECT_FALSE(blobs.read(hash).has_value());
  EXPECT_EQ(blobs.stream(std::string(64, 'a'), 1 << 20, collect), BlobStore::Streamed::Unknown);
  std::filesystem::remove_all(root);
}

TEST(FarmMemory, AnUnchangedAssetIsNotReadAgainWhenItsSceneIsSubmittedAgain) {
  FarmHarness farm;
  std::ofstream(farm.options.assetRoot / "wood.mtl") << "newmtl wood\nmap_Kd maps/wood.png\n";
  std::filesystem::create_directories(farm.options.assetRoot / "maps");
  std::ofstream(farm.options.assetRoot / "maps/wood.png") << std::string(3000, 'w');
  std::ofstream(farm.options.assetRoot / "box.obj")
      << "mtllib wood.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n";
  scheduler::ManualClock clock;
  MasterCore core(farm.options, clock);
  v1::JobSpec spec = testing::smallJob("a.exr");
  spec.mutable_scene()->mutable_objects(0)->mutable_mesh()->set_path("box.obj");
  const std::string first = core.submit(spec);
  EXPECT_EQ(core.assetScans().hits(), 0u);
  spec.set_output_pattern("b.exr");
  core.submit(spec);
  EXPECT_EQ(core.assetScans().hits(), 3u);  // the OBJ, its MTL and its texture
  // A file written since is read again, and the new bytes are what the new job ships.
  std::ofstream(farm.options.assetRoot / "maps/wood.png") << std::string(4000, 'v');
  spec.set_output_pattern("c.exr");
  const std::string third = core.submit(spec);
  EXPECT_EQ(core.assetScans().hits(), 5u);
  auto textureHash = [&](const std::string& id) {
    while (auto grant = core.scheduler().lease("w")) {
      if (grant->task.jobId != id) continue;
      const v1::TaskAssignment task = core.assignment(*grant);
      for (const auto& asset : task.assets())
        if (asset.path() == "maps/wood.png") return asset.content_hash();
    }
    return std::string();
  };
  EXPECT_EQ(textureHash(first), contentHash(std::string(3000, 'w')));
  EXPECT_EQ(textureHash(third), contentHash(std::string(4000, 'v')));
}

// Whether this process holds `file` open (the master reading an asset).
bool fileIsOpen(const std::filesystem::path& file) {
  std::error_code error;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", error)) {
    std::error_code unreadable;
    if (std::filesystem::read_symlink(fd.path(), unreadable) == file) return true;
  }
  return false;
}

TEST(FarmMemory, ALargeAssetBeingHashedDoesNotHoldUpOtherJobsAssignments) {
  FarmHarness farm;
  scheduler::ManualClock clock;
  MasterCore core(farm.options, clock);
  core.submit(testing::smallJob("other.exr"));
  const auto grant = core.scheduler().lease("w");
  ASSERT_TRUE(grant);
  const auto huge = farm.options.assetRoot / "huge.png";
  std::ofstream(huge) << "x";
  std::filesystem::resize_file(huge, 512u << 20);  // sparse: costs hashing, not disk
  v1::JobSpec big = testing::smallJob("big.exr");
  big.mutable_scene()->mutable_materials(0)->set_map_kd("huge.png");
  std::thread submitter([&] { core.submit(big); });
  const auto resolved = std::filesystem::canonical(huge);
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fileIsOpen(resolved) && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::yield();
  ASSERT_TRUE(fileIsOpen(resolved)) << "the submit never read the texture";
  // While the texture is being read and hashed, another job's assignment is answered.
  const v1::TaskAssignment task = core.assignment(*grant);
  EXPECT_TRUE(fileIsOpen(resolved)) << "the assignment waited for the hashing to end";
  EXPECT_FALSE(task.scene_hash().empty());
  submitter.join();
  EXPECT_EQ(core.scheduler().list(true).size(), 2u);
}

TEST(FarmMemory, EndedJobsLetGoOfTheirScenesAndOnlyTheNewestAreRemembered) {
  FarmHarness farm;
  farm.options.keepEndedJobs = 1;
  scheduler::ManualClock clock;
  MasterCore core(farm.options, clock);
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    v1::JobSpec spec = testing::smallJob(fmt::format("kept{}.exr", i));
    spec.mutable_scene()->mutable_camera()->set_fov_degrees(40 + i);  // three scenes
    ids.push_back(core.submit(spec));
  }
  EXPECT_EQ(core.blobs().size(), 3u);
  while (auto grant = core.scheduler().lease("w")) {
    ImageBuffer tile(grant->task.width(), grant->task.height(), {"R", "G", "B", "A"});
    core.intake().accept(grant->lease.id, encodeExr(tile, {grant->task.x0, grant->task.y0}).bytes);
  }
  while (core.assembleNextFrame()) {
  }
  for (const auto& id : ids) ASSERT_EQ(core.scheduler().status(id).state(), v1::JOB_DONE);
  core.releaseEndedJobs();
  EXPECT_EQ(core.blobs().size(), 0u) << "an ended job's scene stays in memory";
  core.forgetOldJobs();
  EXPECT_THROW(core.scheduler().status(ids[0]), scheduler::JobNotFound);
  EXPECT_THROW(core.scheduler().status(ids[1]), scheduler::JobNotFound);
  EXPECT_EQ(core.scheduler().status(ids[2]).state(), v1::JOB_DONE);
  // The frames stay where they were delivered.
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(std::filesystem::exists(farm.options.outputRoot / fmt::format("kept{}.exr", i)));
}

}  // namespace
}  // namespace tessera::node
