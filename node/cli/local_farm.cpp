#include "node/cli/local_farm.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <random>
#include <thread>

#include "node/cli/farm_client.h"
#include "node/cli/thread_share.h"
#include "node/common/invalid_job.h"
#include "node/master/master_server.h"
#include "node/worker/farm_worker.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

std::string randomToken() {
  std::random_device random;
  return fmt::format("{:08x}{:08x}{:08x}{:08x}", random(), random(), random(), random());
}

// Removes the farm's private state (spool, radiosity blobs, the workers' cache) however the run
// ends. Removing a directory can wait on the disk (on ext4 mounted with `discard`, each rmdir
// discards the directory's block synchronously, about 3 ms on the reference VM), so the farm
// makes few of them and the top-level ones are removed side by side.
struct ScratchDirectory {
  std::filesystem::path path;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::vector<std::thread> removals;
    try {
      for (std::filesystem::directory_iterator entry(path, ignored), end; entry != end;
           entry.increment(ignored))
        if (entry->is_directory(ignored))
          removals.emplace_back([directory = entry->path()] {
            std::error_code error;
            std::filesystem::remove_all(directory, error);
          });
    } catch (const std::exception&) {
      // No thread to spare (or no memory): what is left goes one after another below.
    }
    for (auto& removal : removals) removal.join();
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

int runLocalFarm(const LocalFarmOptions& options, LocalFarmReport* report) {
  if (options.output.empty()) throw InvalidJob("output", "an output path is required");
  const v1::Scene scene = options.scene ? *options.scene : loadSceneFile(options.scenePath);
  const std::filesystem::path output = std::filesystem::absolute(options.output);
  if (output.parent_path().string().find('#') != std::string::npos)
    throw InvalidJob("output", "'#' frame numbers belong in the file name, not the directory");

  const std::vector<int> workerThreads = shareThreads(
      options.threads, options.workers, static_cast<int>(std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(workerThreads.size());

  // The farm's own lines (registrations, assembled frames) are noise for a quiet render.
  struct ScopedLogLevel {
    spdlog::level::level_enum saved = spdlog::get_level();
    explicit ScopedLogLevel(bool quiet) {
      if (quiet) spdlog::set_level(spdlog::level::warn);
    }
    ~ScopedLogLevel() { spdlog::set_level(saved); }
  } logLevel(options.quiet);
  ScratchDirectory scratch{std::filesystem::temp_directory_path() /
                           fmt::format("tessera-local-farm-{}-{}", getpid(), randomToken())};
  // The master's state (spool/, radiosity/) and the workers' one shared cache (blobs/, roots/;
  // AssetCache allows several workers in one directory) sit side by side in the scratch
  // directory: their names do not meet, and every directory made is one more to remove.
  MasterOptions master;
  master.listenAddress = "127.0.0.1:0";
  master.dataDirectory = scratch.path;
  master.outputRoot = output.parent_path();
  master.assetRoot = options.scenePath.empty()
                         ? std::filesystem::current_path()
                         : std::filesystem::absolute(options.scenePath).parent_path();
  master.clientToken = randomToken();
  master.workerToken = randomToken();
  master.heartbeatIntervalMs = 1000;
  master.throwawayState = true;  // the scratch directory goes with the process
  MasterServer farm(master);
  const std::string address = fmt::format("127.0.0.1:{}", farm.port());

  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<FarmWorker>> pool;
  std::vector<std::thread> threads;
  for (int i = 0; i < workers; ++i) {
    WorkerOptions worker;
    worker.masterAddress = address;
    worker.token = master.workerToken;
    worker.threads = workerThreads[i];
    worker.cacheDirectory = scratch.path;
    worker.hostname = fmt::format("local-{}", i);
    worker.backend = options.backend;
    worker.leaseWaitMs = 200;
    pool.push_back(std::make_unique<FarmWorker>(worker));
  }
  for (auto& worker : pool) threads.emplace_back([&stop, w = worker.get()] { w->run(stop); });
  // The stop flag first, so that a worker whose long poll ends asks for no further task.
  struct StopWorkers {
    std::atomic<bool>& stop;
    MasterServer& farm;
    std::vector<std::thread>& threads;
    ~StopWorkers() {
      stop = true;
      farm.endLongPolls();
      for (auto& thread : threads) thread.join();
    }
  } stopWorkers{stop, farm, threads};

  v1::JobSpec spec;
  spec.set_name(options.scenePath.filename().string());
  *spec.mutable_scene() = scene;
  spec.set_output_pattern(output.filename().string());
  if (options.frameStart || options.frameEnd) {
    spec.set_frame_start(options.frameStart.value_or(*options.frameEnd));
    spec.set_frame_end(options.frameEnd.value_or(*options.frameStart));
  }
  spec.set_write_preview(options.writePreview);
  // Tiles cross loopback only: compressing them costs time and saves nothing.
  spec.set_compression(v1::TILE_COMPRESSION_NONE);
  if (options.adaptive) *spec.mutable_adaptive() = *options.adaptive;
  FarmClient client(address, master.clientToken);
  std::string jobId;
  try {
    jobId = client.submit(spec);
  } catch (const FarmCallError& error) {
    if (error.code == grpc::StatusCode::INVALID_ARGUMENT) throw InvalidJob("job", error.what());
    throw;
  }
  uint32_t framesReported = 0;
  const v1::JobStatus done = client.watch(jobId, 500, [&](const v1::JobStatus& status) {
    if (options.quiet) return;
    if (status.frames_done() != framesReported || status.tiles_done() == status.tiles_total()) {
      framesReported = status.frames_done();
      spdlog::info("{}", describeStatus(status));
    }
  });
  uint64_t rendered = 0;
  for (const auto& worker : pool) rendered += worker->counters().tilesRendered.load();
  if (report) {
    report->tilesRendered = rendered;
    report->error = done.error();
  }
  if (done.state() != v1::JOB_DONE) {
    spdlog::error("local farm: {}", describeStatus(done));
    return 1;
  }
  if (!options.quiet)
    spdlog::info("local farm: {} frame(s) written with {} worker(s), {} tile renders",
                 done.frames_done(), workers, rendered);
  return 0;
}

}  // namespace tessera::node
