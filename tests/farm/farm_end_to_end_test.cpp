// The farm with the real renderer: local farm and separate processes give the pixels of an
// in-process render, whatever the worker count, tile size or faults.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <fstream>

#include "child_process.h"
#include "farm_fixture.h"
#include "node/cli/local_farm.h"
#include "render_reference.h"
#include "renderer/image_io/exr_file.h"

namespace tessera::node {
namespace {

using testing::ChildProcess;

std::filesystem::path writeScene(const std::filesystem::path& directory, const v1::Scene& scene) {
  std::filesystem::create_directories(directory);
  const auto file = directory / "scene.json";
  std::string json;
  google::protobuf::util::MessageToJsonString(scene, &json);
  std::ofstream(file) << json;
  return file;
}

std::vector<float> framePixels(const std::filesystem::path& file) {
  return readExrFile(file).image.pixels;
}

TEST(FarmEndToEnd, LocalFarmMatchesInProcessForAnyWorkerCountAndTileSize) {
  const auto root = testing::scratch("local");
  v1::Scene scene = testing::tinyMotionScene();
  const auto reference1 = testing::inProcessPixels(scene, 1);
  const auto reference2 = testing::inProcessPixels(scene, 2);
  EXPECT_NE(reference1, reference2) << "the ball should move between frames";
  int run = 0;
  for (const auto& [workers, tileSize] :
       std::vector<std::pair<int, int>>{{1, 32}, {3, 64}, {3, 16}}) {
    scene.mutable_render()->set_tile_size(tileSize);
    LocalFarmOptions options;
    options.scenePath = std::string(TESSERA_SOURCE_DIR) + "/scenes/motion-blur.txtpb";
    options.scene = scene;
    options.output = (root / fmt::format("run{}", run++) / "mb.####.exr").string();
    options.frameStart = 1;
    options.frameEnd = 2;
    options.workers = workers;
    options.quiet = true;
    std::filesystem::create_directories(std::filesystem::path(options.output).parent_path());
    LocalFarmReport report;
    ASSERT_EQ(runLocalFarm(options, &report), 0) << report.error;
    const auto directory = std::filesystem::path(options.output).parent_path();
    EXPECT_EQ(framePixels(directory / "mb.0001.exr"), reference1)
        << workers << " workers, tile " << tileSize;
    EXPECT_EQ(framePixels(directory / "mb.0002.exr"), reference2)
        << workers << " workers, tile " << tileSize;
    EXPECT_TRUE(std::filesystem::exists(directory / "mb.0001.png"));
  }
  std::filesystem::remove_all(root);
}

TEST(FarmEndToEnd, LocalFarmRefusesABadOutputWithAClearError) {
  LocalFarmOptions options;
  options.scenePath = std::string(TESSERA_SOURCE_DIR) + "/scenes/motion-blur.txtpb";
  options.scene = testing::tinyMotionScene();
  options.output = "/tmp/frames/out.png";
  options.quiet = true;
  try {
    runLocalFarm(options);
    FAIL() << "accepted a PNG output";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("spec.output_pattern"), std::string::npos)
        << error.what();
  }
}

// A master and workers as separate `tessera` processes.
class FarmProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    root = testing::scratch("processes");
    scene = testing::tinyMotionScene(64, 48, 16);
    sceneFile = writeScene(root / "assets", scene);
  }
  void TearDown() override {
    workers.clear();
    master.reset();
    std::filesystem::remove_all(root);
  }

  void startMaster(const std::string& listen = "127.0.0.1:0") {
    std::filesystem::remove(root / "port");
    master = std::make_unique<ChildProcess>(
        std::vector<std::string>{
            "master", "--listen", listen, "--data", (root / "data").string(), "--output-root",
            (root / "out").string(), "--asset-root", (root / "assets").string(), "--port-file",
            (root / "port").string(), "--lease-seconds", "1", "--heartbeat-ms", "200"},
        root / "master.log", environment);
    port = testing::waitForFile(root / "port");
    ASSERT_FALSE(port.empty()) << master->output();
  }
  void startWorker() {
    workers.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{"worker", "--verbose", "--master", "127.0.0.1:" + port,
                                 "--threads", "1", "--cache",
                                 (root / fmt::format("cache{}", workers.size())).string()},
        root / fmt::format("worker{}.log", workers.size()), environment));
  }
  FarmClient client() { return FarmClient("127.0.0.1:" + port, "client-token"); }
  std::string submit(int frames) {
    v1::JobSpec spec;
    spec.set_name("processes");
    *spec.mutable_scene() = scene;
    spec.set_frame_start(1);
    spec.set_frame_end(frames);
    spec.set_output_pattern("shot.####.exr");
    return client().submit(spec);
  }
  int rendersLogged() const {
    int count = 0;
    for (const auto& worker : workers) {
      const std::string log = worker->output();
      for (size_t at = log.find("rendered job"); at != std::string::npos;
           at = log.find("rendered job", at + 1))
        ++count;
    }
    return count;
  }
  void expectMatchesInProcess(int frames) {
    for (int frame = 1; frame <= frames; ++frame)
      EXPECT_EQ(framePixels(root / "out" / fmt::format("shot.{:04}.exr", frame)),
                testing::inProcessPixels(scene, frame))
          << "frame " << frame;
  }

  std::filesystem::path root, sceneFile;
  v1::Scene scene;
  std::vector<std::string> environment{"TESSERA_CLIENT_TOKEN=client-token",
                                       "TESSERA_WORKER_TOKEN=worker-token"};
  std::unique_ptr<ChildProcess> master;
  std::vector<std::unique_ptr<ChildProcess>> workers;
  std::string port;
};

TEST_F(FarmProcesses, MasterAndTwoWorkerProcessesMatchInProcess) {
  startMaster();
  startWorker();
  startWorker();
  const std::string id = submit(2);
  const v1::JobStatus done = client().watch(id, 100, nullptr);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error() << master->output();
  expectMatchesInProcess(2);
  EXPECT_EQ(rendersLogged(), static_cast<int>(done.tiles_total()));
  master->kill(SIGTERM);
  EXPECT_EQ(master->wait(), 0) << master->output();
}

TEST_F(FarmProcesses, WorkerKilledMidTaskStillGivesTheSameFrames) {
  startMaster();
  startWorker();
  const std::string id = submit(1);
  while (client().status(id).tasks_running() == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  workers[0]->kill(SIGKILL);
  EXPECT_EQ(workers[0]->wait(), 128 + SIGKILL);
  startWorker();
  const v1::JobStatus done = client().watch(id, 100, nullptr);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  expectMatchesInProcess(1);
}

TEST_F(FarmProcesses, MasterKilledAndRestartedFinishesWithoutRedoingFinishedTiles) {
  startMaster();
  startWorker();
  const std::string id = submit(2);
  uint64_t doneBeforeKill = 0;
  while ((doneBeforeKill = client().status(id).tiles_done()) < 10)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  master->kill(SIGKILL);
  EXPECT_EQ(master->wait(), 128 + SIGKILL);
  const std::string firstPort = port;
  startMaster("127.0.0.1:" + firstPort);  // the worker keeps retrying the same address
  ASSERT_EQ(port, firstPort);
  const v1::JobStatus resumed = client().status(id);
  EXPECT_GE(resumed.tiles_done(), doneBeforeKill) << "accepted tiles were lost";
  const v1::JobStatus done = client().watch(id, 100, nullptr);
  ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
  expectMatchesInProcess(2);
  // At most the tiles in flight at the kill (one rendering, one prefetched) are rendered twice.
  const int renders = rendersLogged();
  EXPECT_GE(renders, static_cast<int>(done.tiles_total()));
  EXPECT_LE(renders, static_cast<int>(done.tiles_total()) + 2)
      << "finished tiles were rendered again";
}

TEST_F(FarmProcesses, ProcessesRefuseAWrongToken) {
  startMaster();
  FarmClient wrong("127.0.0.1:" + port, "not-the-token");
  try {
    wrong.list(true);
    FAIL() << "listed jobs with a wrong token";
  } catch (const FarmCallError& error) {
    EXPECT_EQ(error.code, grpc::StatusCode::UNAUTHENTICATED);
  }
  ChildProcess worker({"worker", "--master", "127.0.0.1:" + port, "--token", "client-token"},
                      root / "bad-worker.log");
  EXPECT_EQ(worker.wait(), 2) << worker.output();
  EXPECT_NE(worker.output().find("refused the worker token"), std::string::npos);
}

// A port nobody listens on right now, for a child's --health-listen.
int freePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t length = sizeof(address);
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(fd);
  return ntohs(address.sin_port);
}

TEST_F(FarmProcesses, ClientVerbsAndWorkerHealth) {
  startMaster();
  const int healthPort = freePort();
  workers.push_back(std::make_unique<ChildProcess>(
      std::vector<std::string>{"worker", "--master", "127.0.0.1:" + port, "--threads", "1",
                               "--cache", (root / "cache-verbs").string(), "--health-listen",
                               fmt::format("127.0.0.1:{}", healthPort)},
      root / "worker-verbs.log", environment));
  const std::string master = "127.0.0.1:" + port;
  ChildProcess submit({"submit", sceneFile.string(), "--master", master, "-o", "verbs.####.exr",
                       "--frames", "1", "--watch"},
                      root / "submit.log", environment);
  ASSERT_EQ(submit.wait(), 0) << submit.output();
  EXPECT_NE(submit.output().find("j-1"), std::string::npos) << submit.output();
  EXPECT_NE(submit.output().find("DONE"), std::string::npos) << submit.output();
  EXPECT_TRUE(std::filesystem::exists(root / "out/verbs.0001.exr"));
  EXPECT_TRUE(std::filesystem::exists(root / "out/verbs.0001.png"));
  ChildProcess status({"status", "--all", "--master", master}, root / "status.log", environment);
  ASSERT_EQ(status.wait(), 0) << status.output();
  EXPECT_NE(status.output().find("j-1"), std::string::npos) << status.output();
  ChildProcess cancel({"cancel", "j-404", "--master", master}, root / "cancel.log", environment);
  EXPECT_NE(cancel.wait(), 0);
  EXPECT_NE(cancel.output().find("no job j-404"), std::string::npos) << cancel.output();
  ChildProcess escape({"submit", sceneFile.string(), "--master", master, "-o", "../up.exr"},
                      root / "escape.log", environment);
  EXPECT_NE(escape.wait(), 0);
  EXPECT_NE(escape.output().find("spec.output_pattern"), std::string::npos) << escape.output();
  // The worker serves grpc.health.v1 too: SERVING.
  EXPECT_EQ(testing::healthCheck(fmt::format("127.0.0.1:{}", healthPort)),
            std::string("\x08\x01", 2));
}

}  // namespace
}  // namespace tessera::node
