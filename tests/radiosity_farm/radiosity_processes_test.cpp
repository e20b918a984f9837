// Farm radiosity with real processes and the local farm: the frames equal an in-process render
// whatever the worker count, and when a worker is killed with SIGKILL during a round.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "node/cli/farm_client.h"
#include "node/cli/local_farm.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/scene_loader.h"
#include "tests/farm/child_process.h"
#include "tests/farm/render_reference.h"

namespace tessera::node {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(TESSERA_SOURCE_DIR) / "scenes";

// Enough patches that a round takes a while on one thread.
v1::Scene cube(double patchSize) {
  v1::Scene scene = loadSceneFile(kScenes / "radiosity-cube.txtpb");
  scene.mutable_camera()->set_width(24);
  scene.mutable_camera()->set_height(24);
  scene.mutable_render()->set_samples_per_pixel(1);
  scene.mutable_render()->set_tile_size(8);
  auto* r = scene.mutable_render()->mutable_radiosity();
  r->set_patch_size(patchSize);
  r->set_hemicube_resolution(32);
  r->set_shooters_per_round(8);
  r->set_shooting_threshold(0.02);
  return scene;
}

fs::path scratch(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  auto directory =
      fs::temp_directory_path() / fmt::format("tessera-rfp-{}-{}-{}", getpid(), test->name(), name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

TEST(RadiosityFarm, LocalFarmFramesEqualInProcessForOneAndTwoWorkers) {
  const v1::Scene scene = cube(0.25);
  const auto reference = testing::inProcessPixels(scene, 0);
  for (int workers : {1, 2}) {
    const auto root = scratch(fmt::format("w{}", workers));
    LocalFarmOptions options;
    options.scenePath = kScenes / "radiosity-cube.txtpb";
    options.scene = scene;
    options.output = (root / "cube.exr").string();
    options.frameStart = 0;
    options.frameEnd = 0;
    options.workers = workers;
    options.quiet = true;
    LocalFarmReport report;
    ASSERT_EQ(runLocalFarm(options, &report), 0) << report.error;
    EXPECT_EQ(readExrFile(root / "cube.exr").image.pixels, reference) << workers << " workers";
    fs::remove_all(root);
  }
}

TEST(RadiosityFarm, AutoAtFewSamplesIsSolvedOnTheFarmWithTheCheapHybridsSettings) {
  v1::Scene scene = loadSceneFile(kScenes / "radiosity-cube.txtpb");
  scene.mutable_camera()->set_width(16);
  scene.mutable_camera()->set_height(16);
  scene.mutable_render()->set_integrator(v1::INTEGRATOR_AUTO);
  scene.mutable_render()->set_samples_per_pixel(4);
  scene.mutable_render()->mutable_radiosity()->clear_patch_size();
  const auto root = scratch("auto");
  LocalFarmOptions options;
  options.scenePath = kScenes / "radiosity-cube.txtpb";
  options.scene = scene;
  options.output = (root / "cube.exr").string();
  options.frameStart = 0;
  options.frameEnd = 0;
  options.workers = 1;
  options.quiet = true;
  LocalFarmReport report;
  ASSERT_EQ(runLocalFarm(options, &report), 0) << report.error;
  EXPECT_EQ(readExrFile(root / "cube.exr").image.pixels, testing::inProcessPixels(scene, 0));
  fs::remove_all(root);
}

TEST(RadiosityFarm, WorkerKilledDuringARoundGivesTheSameFrame) {
  const auto root = scratch("kill");
  const std::vector<std::string> environment{"TESSERA_CLIENT_TOKEN=client-token",
                                             "TESSERA_WORKER_TOKEN=worker-token"};
  testing::ChildProcess master(
      {"master", "--listen", "127.0.0.1:0", "--data", (root / "data").string(), "--output-root",
       (root / "out").string(), "--asset-root", kScenes.string(), "--port-file",
       (root / "port").string(), "--lease-seconds", "1", "--heartbeat-ms", "200"},
      root / "master.log", environment);
  const std::string port = testing::waitForFile(root / "port");
  ASSERT_FALSE(port.empty()) << master.output();
  std::vector<std::unique_ptr<testing::ChildProcess>> workers;
  auto startWorker = [&] {
    workers.push_back(std::make_unique<testing::ChildProcess>(
        std::vector<std::string>{"worker", "--master", "127.0.0.1:" + port, "--threads", "1",
                                 "--cache",
                                 (root / fmt::format("cache{}", workers.size())).string()},
        root / fmt::format("worker{}.log", workers.size()), environment));
  };
  startWorker();
  startWorker();
  const v1::Scene scene = cube(0.125);
  v1::JobSpec spec;
  spec.set_name("radiosity");
  *spec.mutable_scene() = scene;
  spec.set_frame_start(0);
  spec.set_frame_end(0);
  spec.set_output_pattern("cube.exr");
  spec.set_radiosity_round_tasks(2);
  FarmClient client("127.0.0.1:" + port, "client-token");
  const std::string id = client.submit(spec);
  // Kill a worker while a round is being shot (a shooter task is leased, the solve not done).
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool killedMidRound = false;
  while (std::chrono::steady_clock::now() < giveUp) {
    const v1::JobStatus status = client.status(id);
    ASSERT_EQ(status.radiosity_size(), 1);
    if (status.radiosity(0).done()) break;
    if (status.radiosity(0).rounds() >= 1 && status.tasks_running() > 0) {
      workers[0]->kill(SIGKILL);
      killedMidRound = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(killedMidRound) << "the solve ended before a worker could be killed in a round";
  EXPECT_EQ(workers[0]->wait(), 128 + SIGKILL);
  startWorker();
  const v1::JobStatus done = client.watch(id, 100, nullptr);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error() << master.output();
  ASSERT_EQ(done.radiosity_size(), 1);
  EXPECT_TRUE(done.radiosity(0).done());
  EXPECT_EQ(readExrFile(root / "out" / "cube.exr").image.pixels,
            testing::inProcessPixels(scene, 0));
  master.kill(SIGTERM);
  master.wait();
  fs::remove_all(root);
}

}  // namespace
}  // namespace tessera::node
