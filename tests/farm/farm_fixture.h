#pragma once
// A master and worker threads in one process over real gRPC on 127.0.0.1, with a test double
// renderer whose pixels are a pure function of (frame, x, y, channel), exact in half precision.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>
#include <vector>

#include "node/cli/farm_client.h"
#include "node/common/generic_unary_call.h"
#include "node/master/master_server.h"
#include "node/worker/farm_worker.h"
#include "node/worker/tile_backend.h"
#include "renderer/tile_renderer.h"
#include "tests/support/scene_builders.h"

namespace tessera::node::testing {

inline float patternValue(int frame, int x, int y, size_t channel) {
  return static_cast<float>((frame * 7 + x * 3 + y * 5 + static_cast<int>(channel)) % 256) / 256.0f;
}

// Renders the pattern; counts renders; can be told to hang until its lease is called off.
class PatternBackend final : public TileBackend {
 public:
  ImageBuffer render(const std::string&, const v1::Scene& scene, const std::filesystem::path&,
                     int frame, PixelRect rect, const std::atomic<bool>& cancel,
                     RenderStats&) override {
    renders++;
    if (hangUntilCancelled) {
      hanging++;
      const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!cancel && std::chrono::steady_clock::now() < giveUp)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (cancel) stoppedByCancel++;
    }
    ImageBuffer tile(rect.width(), rect.height(), outputChannels(scene));
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x)
        for (size_t c = 0; c < tile.channelCount(); ++c)
          tile.at(x, y, c) = patternValue(frame, rect.x0 + x, rect.y0 + y, c);
    return tile;
  }

  std::atomic<int> renders{0};
  std::atomic<bool> hangUntilCancelled{false};
  std::atomic<int> hanging{0};
  std::atomic<int> stoppedByCancel{0};
};

using tessera::testing::vec;

// A small valid scene: one sphere under a point light, `width` x `height` pixels.
inline v1::Scene smallScene(int width = 100, int height = 70, int tileSize = 32) {
  v1::Scene scene;
  auto* camera = scene.mutable_camera();
  *camera->mutable_position() = vec(0, 0, 5);
  *camera->mutable_look_at() = vec(0, 0, 0);
  camera->set_fov_degrees(40);
  camera->set_width(width);
  camera->set_height(height);
  auto* material = scene.add_materials();
  material->set_name("grey");
  material->mutable_diffuse()->set_r(0.5);
  material->mutable_diffuse()->set_g(0.5);
  material->mutable_diffuse()->set_b(0.5);
  auto* object = scene.add_objects();
  object->set_name("ball");
  *object->mutable_sphere()->mutable_center() = vec(0, 0, 0);
  object->mutable_sphere()->set_radius(1);
  object->set_material("grey");
  auto* light = scene.add_lights();
  light->set_name("key");
  *light->mutable_point()->mutable_position() = vec(3, 3, 3);
  light->mutable_point()->mutable_intensity()->set_r(10);
  light->mutable_point()->mutable_intensity()->set_g(10);
  light->mutable_point()->mutable_intensity()->set_b(10);
  scene.mutable_render()->set_samples_per_pixel(1);
  scene.mutable_render()->set_tile_size(tileSize);
  return scene;
}

inline v1::JobSpec smallJob(const std::string& output, int frames = 1) {
  v1::JobSpec spec;
  spec.set_name("test");
  *spec.mutable_scene() = smallScene();
  spec.set_frame_start(1);
  spec.set_frame_end(frames);
  spec.set_output_pattern(output);
  return spec;
}

inline std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

inline std::filesystem::path scratch(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  auto directory = std::filesystem::temp_directory_path() /
                   ("tessera-farm-" + std::to_string(getpid()) + "-" + test->name() + "-" + name);
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  return directory;
}

// Calls grpc.health.v1.Health/Check for the whole server through a generic stub (the health
// proto's generated code is not shipped); returns the response bytes, or the error text.
inline std::string healthCheck(const std::string& address) {
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  context.set_wait_for_ready(true);
  // HealthCheckRequest{service: ""} is the empty message.
  const GenericReply reply = genericUnaryCall(stub, context, "/grpc.health.v1.Health/Check", "");
  if (!reply.status.ok()) return "error: " + reply.status.error_message();
  if (!reply.bytes) return "error: undecodable response";
  return *reply.bytes;
}

class FarmHarness {
 public:
  explicit FarmHarness(const std::string& name = "farm") : root(scratch(name)) {
    options.listenAddress = "127.0.0.1:0";
    options.dataDirectory = root / "data";
    options.outputRoot = root / "out";
    options.assetRoot = root / "assets";
    options.clientToken = "client-secret";
    options.workerToken = "worker-secret";
    options.heartbeatIntervalMs = 100;
    options.scheduling.leaseDurationMs = 3000;
    options.scheduling.backoffBaseMs = 20;
    options.scheduling.backoffMaxMs = 200;
    std::filesystem::create_directories(options.assetRoot);
  }
  ~FarmHarness() {
    stopWorkers();
    master.reset();
    std::filesystem::remove_all(root);
  }

  void startMaster() {
    master = std::make_unique<MasterServer>(options);
    if (port == 0) port = master->port();
    options.listenAddress = address();  // a restarted master comes back on the same port
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(port); }

  // `backend` null: the real renderer.
  void startWorkers(int count, std::shared_ptr<TileBackend> backend) {
    for (int i = 0; i < count; ++i) {
      WorkerOptions worker;
      worker.masterAddress = address();
      worker.token = options.workerToken;
      worker.threads = 1;
      worker.cacheDirectory = root / ("cache" + std::to_string(workers.size()));
      worker.backend = backend;
      worker.leaseWaitMs = 200;
      workers.push_back(std::make_unique<FarmWorker>(worker));
      FarmWorker* running = workers.back().get();
      threads.emplace_back([this, running] { running->run(stopping); });
    }
  }

  void stopWorkers() {
    stopping = true;
    for (auto& thread : threads) thread.join();
    threads.clear();
  }

  FarmClient client() { return FarmClient(address(), options.clientToken); }

  // Waits (bounded) for the job to reach a final state and returns it.
  v1::JobStatus waitForJob(const std::string& jobId) { return client().watch(jobId, 20, nullptr); }

  std::filesystem::path root;
  MasterOptions options;
  int port = 0;
  std::unique_ptr<MasterServer> master;
  std::atomic<bool> stopping{false};
  std::vector<std::unique_ptr<FarmWorker>> workers;
  std::vector<std::thread> threads;
};

// A job rendered on a fresh loopback farm of `workers` workers: the state it ended in, and the
// bytes of its one output file when it ended DONE.
struct FarmRender {
  std::string bytes;
  v1::JobStatus status;
};

inline FarmRender renderJobOnFarm(int workers, const std::string& name, const v1::JobSpec& spec) {
  FarmHarness farm(name);
  farm.startMaster();
  farm.startWorkers(workers, nullptr);
  auto client = farm.client();
  const std::string id = client.submit(spec);
  FarmRender rendered;
  rendered.status = farm.waitForJob(id);
  if (rendered.status.state() == v1::JOB_DONE)
    rendered.bytes = fileBytes(farm.options.outputRoot / spec.output_pattern());
  return rendered;
}

}  // namespace tessera::node::testing
