// The farm's plumbing over real gRPC on loopback, with the pattern renderer.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <set>

#include "farm_fixture.h"
#include "node/common/call_auth.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/exr_memory.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {
namespace {

using testing::FarmHarness;
using testing::PatternBackend;

void expectPatternFrame(const std::filesystem::path& file, int frame) {
  const ExrImage image = readExrFile(file);
  ASSERT_EQ(image.image.width, 100);
  ASSERT_EQ(image.image.height, 70);
  ASSERT_EQ(image.image.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 100; ++x)
      for (size_t c = 0; c < 4; ++c)
        ASSERT_EQ(image.image.at(x, y, c), testing::patternValue(frame, x, y, c))
            << file << " pixel " << x << "," << y;
}

std::vector<std::string> runJob(int workers, int frames, int tileSize, const std::string& name) {
  FarmHarness farm(name);
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(workers, backend);
  v1::JobSpec spec = testing::smallJob("shots/shot.####.exr", frames);
  spec.set_tile_size(tileSize);
  const std::string id = farm.client().submit(spec);
  const v1::JobStatus done = farm.waitForJob(id);
  EXPECT_EQ(done.state(), v1::JOB_DONE) << done.error();
  std::vector<std::string> bytes;
  for (int frame = 1; frame <= frames; ++frame)
    bytes.push_back(
        testing::fileBytes(farm.options.outputRoot / fmt::format("shots/shot.{:04}.exr", frame)));
  return bytes;
}

TEST(FarmGrpc, MasterAndThreeWorkersRenderASequence) {
  FarmHarness farm;
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  farm.startWorkers(3, backend);
  const std::string id = farm.client().submit(testing::smallJob("seq/shot.####.exr", 3));
  std::vector<uint64_t> tilesSeen;
  const v1::JobStatus done = farm.client().watch(
      id, 10, [&](const v1::JobStatus& event) { tilesSeen.push_back(event.tiles_done()); });
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  EXPECT_EQ(done.tiles_total(), 36u);
  EXPECT_EQ(done.tiles_done(), 36u);
  EXPECT_EQ(done.frames_done(), 3u);
  EXPECT_TRUE(std::is_sorted(tilesSeen.begin(), tilesSeen.end()));
  EXPECT_EQ(backend->renders.load(), 36) << "a tile was rendered twice without any fault";
  for (int frame = 1; frame <= 3; ++frame)
    expectPatternFrame(farm.options.outputRoot / fmt::format("seq/shot.{:04}.exr", frame), frame);
  EXPECT_EQ(done.outputs_size(), 3);
  // Nothing but the finished frames stands in the output tree.
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(farm.options.outputRoot))
    if (entry.is_regular_file()) {
      ++files;
      EXPECT_EQ(entry.path().extension(), ".exr") << entry.path();
    }
  EXPECT_EQ(files, 3);
  // Each worker fetched the scene once, however many tiles it rendered.
  for (const auto& worker : farm.workers) EXPECT_LE(worker->counters().blobsFetched.load(), 1u);
}

TEST(FarmGrpc, OneOrThreeWorkersAndAnyTileSizeGiveTheSameBytes) {
  const auto reference = runJob(1, 2, 32, "one");
  EXPECT_EQ(runJob(3, 2, 32, "three"), reference);
  // Tile size changes the file's tiling, not the pixels.
  const auto big = runJob(3, 2, 64, "big");
  for (size_t i = 0; i < big.size(); ++i) {
    const ExrImage a = decodeExr(reference[i], {1LL << 30, 256});
    const ExrImage b = decodeExr(big[i], {1LL << 30, 256});
    EXPECT_EQ(a.image.pixels, b.image.pixels);
  }
}

TEST(FarmGrpc, CallsWithoutTheRightTokenAreUnauthenticatedAndChangeNothing) {
  FarmHarness farm;
  farm.startMaster();
  const v1::JobSpec spec = testing::smallJob("x.exr");
  for (const std::string token : {"", "wrong", "worker-secret"}) {
    FarmClient client(farm.address(), token);
    try {
      client.submit(spec);
      FAIL() << "submitted with token '" << token << "'";
    } catch (const FarmCallError& error) {
      EXPECT_EQ(error.code, grpc::StatusCode::UNAUTHENTICATED) << error.what();
    }
  }
  // The worker API refuses the client token too.
  auto stub = v1::TaskService::NewStub(
      grpc::CreateChannel(farm.address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  addCallToken(context, farm.options.clientToken);
  v1::RegisterWorkerRequest request;
  v1::RegisterWorkerResponse response;
  EXPECT_EQ(stub->RegisterWorker(&context, request, &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(farm.client().list(true).empty());
}

void expectInvalid(FarmHarness& farm, const v1::JobSpec& spec, const std::string& field) {
  try {
    farm.client().submit(spec);
    FAIL() << "accepted a job with a bad " << field;
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::INVALID_ARGUMENT) << error.what();
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(FarmGrpc, OutputAndAssetPathsLeavingTheirRootsAreRefused) {
  FarmHarness farm;
  farm.startMaster();
  expectInvalid(farm, testing::smallJob("../escape.exr"), "spec.output_pattern");
  expectInvalid(farm, testing::smallJob("a/../../escape.exr"), "spec.output_pattern");
  expectInvalid(farm, testing::smallJob("/tmp/absolute.exr"), "spec.output_pattern");
  expectInvalid(farm, testing::smallJob("frame.png"), "spec.output_pattern");
  v1::JobSpec assets = testing::smallJob("ok.exr");
  assets.set_asset_root("../elsewhere");
  expectInvalid(farm, assets, "spec.asset_root");
  v1::JobSpec mesh = testing::smallJob("ok.exr");
  auto* object = mesh.mutable_scene()->add_objects();
  object->set_name("stolen");
  object->mutable_mesh()->set_path("../../etc/passwd.obj");
  expectInvalid(farm, mesh, "spec.scene.objects[1] ('stolen').mesh.path");
  EXPECT_TRUE(farm.client().list(true).empty());
  EXPECT_FALSE(std::filesystem::exists(farm.root / "escape.exr"));
}

TEST(FarmGrpc, LimitsAreRefusedNamingTheField) {
  FarmHarness farm;
  farm.options.limits.render.maxWidth = 512;
  farm.options.limits.render.maxTilesPerJob = 100;
  farm.startMaster();
  v1::JobSpec wide = testing::smallJob("w.exr");
  wide.mutable_scene()->mutable_camera()->set_width(513);
  expectInvalid(farm, wide, "spec.scene.camera.width");
  v1::JobSpec samples = testing::smallJob("s.exr");
  samples.set_samples_per_pixel(1u << 20);
  expectInvalid(farm, samples, "spec.samples_per_pixel");
  v1::JobSpec tiles = testing::smallJob("t.exr", 20);  // 20 frames x 12 tiles > 100
  expectInvalid(farm, tiles, "spec.scene.render.tile_size");
  v1::JobSpec frames = testing::smallJob("f.exr");
  frames.set_frame_start(5);
  frames.set_frame_end(2);
  expectInvalid(farm, frames, "spec.frame_end");
  v1::JobSpec endOnly = testing::smallJob("e.exr");
  endOnly.clear_frame_start();
  expectInvalid(farm, endOnly, "spec.frame_start");
  v1::JobSpec priority = testing::smallJob("p.exr");
  priority.set_priority(1000);
  expectInvalid(farm, priority, "spec.priority");
}

TEST(FarmGrpc, HealthServiceReportsServing) {
  FarmHarness farm;
  farm.startMaster();
  // Field 1 (status) = SERVING (1).
  EXPECT_EQ(testing::healthCheck(farm.address()), std::string("\x08\x01", 2));
}

TEST(FarmGrpc, CancelStopsARunningTaskAndTellsTheClient) {
  FarmHarness farm;
  farm.startMaster();
  auto backend = std::make_shared<PatternBackend>();
  backend->hangUntilCancelled = true;
  farm.startWorkers(1, backend);
  const std::string id = farm.client().submit(testing::smallJob("c.exr"));
  while (backend->hanging.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const v1::JobStatus cancelled = farm.client().cancel(id);
  EXPECT_EQ(cancelled.state(), v1::JOB_CANCELLED);
  // The next heartbeat tells the worker to stop; the render returns without finishing.
  while (backend->stoppedByCancel.load() == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  farm.stopWorkers();
  // The prefetched task of the same job may be called off too, but only one was rendering.
  EXPECT_GE(farm.workers[0]->counters().tilesCancelled.load(), 1u);
  EXPECT_EQ(backend->stoppedByCancel.load(), 1);
  EXPECT_EQ(farm.workers[0]->counters().tilesAccepted.load(), 0u);
  EXPECT_EQ(farm.client().status(id).state(), v1::JOB_CANCELLED);
  EXPECT_FALSE(std::filesystem::exists(farm.options.outputRoot / "c.exr"));
}

}  // namespace
}  // namespace tessera::node

namespace tessera::node {
namespace {

TEST(FarmGrpc, FrameRangeDefaultsToTheSceneTimelineAndFrameZeroAloneIsOneFrame) {
  testing::FarmHarness farm;
  farm.startMaster();
  v1::JobSpec single = testing::smallJob("zero.exr");
  single.set_frame_start(0);
  single.clear_frame_end();
  EXPECT_EQ(farm.client().status(farm.client().submit(single)).tiles_total(), 12u);
  v1::JobSpec timeline = testing::smallJob("timeline.####.exr");
  timeline.clear_frame_start();
  timeline.clear_frame_end();
  timeline.mutable_scene()->mutable_timeline()->set_frame_start(3);
  timeline.mutable_scene()->mutable_timeline()->set_frame_end(6);
  const v1::JobStatus status = farm.client().status(farm.client().submit(timeline));
  EXPECT_EQ(status.frame_start(), 3);
  EXPECT_EQ(status.frame_end(), 6);
  EXPECT_EQ(status.tiles_total(), 4u * 12u);
}

}  // namespace
}  // namespace tessera::node
