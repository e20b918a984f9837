#include "node/worker/farm_worker.h"

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "node/common/call_auth.h"
#include "node/common/credentials.h"
#include "node/common/farm_limits.h"
#include "node/worker/asset_cache.h"
#include "node/worker/radiosity_shooter.h"
#include "node/worker/retry_pause.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/exr_output_settings.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity/solution_serialization.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node {
namespace {

using Clock = std::chrono::steady_clock;

struct Unauthenticated : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string hostName() {
  char name[256] = {};
  gethostname(name, sizeof(name) - 1);
  return name;
}

uint64_t physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && pageSize > 0 ? static_cast<uint64_t>(pages) * pageSize : 0;
}

ExrWriteOptions tileWriteOptions(const v1::TaskAssignment& task, const v1::Scene& scene) {
  // The scene's options; the tile's pixel type and compression are the master's choice.
  ExrWriteOptions options = exrWriteOptions(scene.render().output());
  options.pixelType =
      task.pixel_type() == v1::PIXEL_FLOAT ? ExrPixelType::Float : ExrPixelType::Half;
  switch (task.compression()) {
    case v1::TILE_COMPRESSION_PIZ:
      options.compression = ExrCompression::Piz;
      break;
    case v1::TILE_COMPRESSION_NONE:
      options.compression = ExrCompression::None;
      break;
    default:
      options.compression = ExrCompression::Zip;
      break;
  }
  return options;
}

// Failures of the link or of the master's resources, not of the tile: worth sending again.
bool isTransient(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::DEADLINE_EXCEEDED ||
         code == grpc::StatusCode::RESOURCE_EXHAUSTED || code == grpc::StatusCode::ABORTED;
}

constexpr int kUploadAttempts = 8;

}  // namespace

grpc::ChannelArguments workerChannelArguments() {
  grpc::ChannelArguments arguments;
  // Reconnect within two seconds of a master coming back, however long it was away (gRPC's
  // default backoff grows to two minutes).
  arguments.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  arguments.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  arguments.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  // Notice a dead connection (a master host gone, a dropped link) within 15 s, not at the
  // TCP timeout; the master permits pings this often.
  arguments.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 10000);
  arguments.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 5000);
  arguments.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  arguments.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  return arguments;
}

struct FarmWorker::Impl {
  WorkerOptions options;
  WorkerCounters& counters;
  std::unique_ptr<v1::TaskService::Stub> stub;
  std::unique_ptr<AssetCache> cache;
  std::unique_ptr<RadiosityShooter> shooter;
  std::set<std::pair<std::string, int>> solutionsGiven;  // (scene hash, frame) -> backend
  std::string workerId;
  std::string sessionKey;  // proves this worker is workerId on every call after RegisterWorker
  uint32_t heartbeatMs = 2000;
  uint32_t chunkBytes = kChunkBytes;

  // Leases this worker holds (prefetched, rendering or uploading) and their stop flags.
  std::mutex leasesMutex;
  std::map<std::string, std::shared_ptr<std::atomic<bool>>> held;

  Impl(WorkerOptions workerOptions, WorkerCounters& workerCounters)
      : options(std::move(workerOptions)), counters(workerCounters) {
    auto channel = grpc::CreateCustomChannel(options.masterAddress,
                                             channelCredentials(options.rootCertificate),
                                             workerChannelArguments());
    stub = v1::TaskService::NewStub(channel);
    if (options.cacheDirectory.empty())
      options.cacheDirectory =
          std::filesystem::temp_directory_path() / fmt::format("tessera-worker-cache-{}", getuid());
    cache = std::make_unique<AssetCache>(options.cacheDirectory,
                                         [this](const std::string& hash) { return fetch(hash); });
    if (!options.backend) options.backend = makeRendererBackend(options.threads);
    shooter = std::make_unique<RadiosityShooter>(options.threads);
    if (options.hostname.empty()) options.hostname = hostName();
  }

  void check(const grpc::Status& status, const char* call) {
    if (status.error_code() == grpc::StatusCode::UNAUTHENTICATED)
      throw Unauthenticated(fmt::format("{}: {}", call, status.error_message()));
    if (!status.ok())
      throw std::runtime_error(fmt::format("{}: {} ({})", call, status.error_message(),
                                           static_cast<int>(status.error_code())));
  }

  std::unique_ptr<grpc::ClientContext> context(std::chrono::milliseconds timeout) {
    auto context = std::make_unique<grpc::ClientContext>();
    addCallToken(*context, options.token);
    if (!sessionKey.empty()) addWorkerSession(*context, workerId, sessionKey);
    context->set_deadline(std::chrono::system_clock::now() + timeout);
    return context;
  }

  void registerWorker() {
    v1::RegisterWorkerRequest request;
    request.set_hostname(options.hostname);
    request.set_threads(options.threads > 0 ? options.threads
                                            : std::thread::hardware_concurrency());
    request.set_memory_bytes(physicalMemory());
    v1::RegisterWorkerResponse response;
    sessionKey.clear();
    auto call = context(std::chrono::seconds(10));
    check(stub->RegisterWorker(call.get(), request, &response), "RegisterWorker");
    workerId = response.worker_id();
    sessionKey = response.session_key();
    heartbeatMs = std::max(100u, response.heartbeat_interval_ms());
    chunkBytes = std::clamp(response.max_chunk_bytes(), 1024u, kChunkBytes);
    spdlog::info("worker {} registered with {}", workerId, options.masterAddress);
  }

  std::string fetch(const std::string& hash) {
    v1::GetAssetRequest request;
    request.set_content_hash(hash);
    request.set_worker_id(workerId);
    auto call = context(std::chrono::minutes(5));
    auto reader = stub->GetAsset(call.get(), request);
    std::string bytes;
    v1::GetAssetResponse message;
    while (reader->Read(&message)) {
      if (message.total_bytes() > 0) bytes.reserve(message.total_bytes());
      bytes += message.chunk();
    }
    check(reader->Finish(), "GetAsset");
    counters.blobsFetched++;
    return bytes;
  }

  // One LeaseTask long poll; the lease is held (and heartbeated) from the moment it arrives.
  std::optional<v1::TaskAssignment> leaseOne() {
    v1::LeaseTaskRequest request;
    request.set_worker_id(workerId);
    request.set_wait_ms(options.leaseWaitMs);
    v1::LeaseTaskResponse response;
    auto call = context(std::chrono::milliseconds(options.leaseWaitMs + 10000));
    check(stub->LeaseTask(call.get(), request, &response), "LeaseTask");
    if (!response.has_task()) return std::nullopt;
    std::lock_guard lock(leasesMutex);
    held[response.task().lease_id()] = std::make_shared<std::atomic<bool>>(false);
    return response.task();
  }

  void release(const std::string& leaseId) {
    std::lock_guard lock(leasesMutex);
    held.erase(leaseId);
  }

  std::shared_ptr<std::atomic<bool>> stopFlag(const std::string& leaseId) {
    std::lock_guard lock(leasesMutex);
    auto it = held.find(leaseId);
    return it == held.end() ? std::make_shared<std::atomic<bool>>(true) : it->second;
  }

  // Set when work() returns; wakes the heartbeat thread at once.
  struct WorkEnded {
    std::mutex mutex;
    std::condition_variable changed;
    bool ended = false;
  };

  void heartbeatLoop(const std::atomic<bool>& stop, WorkEnded& done) {
    auto next = Clock::now();
    while (!stop) {
      // After a pause (a slow call, the process stopped) one beat goes at once, then the
      // rhythm resumes: beats missed meanwhile are not made up in a burst.
      next = std::max(next + std::chrono::milliseconds(heartbeatMs), Clock::now());
      {
        std::unique_lock lock(done.mutex);
        // `stop` is polled: whoever sets it has no way to notify this thread.
        while (!stop && !done.ended && Clock::now() < next)
          done.changed.wait_for(lock, std::chrono::milliseconds(20));
        if (done.ended) return;
      }
      if (stop) return;
      v1::HeartbeatRequest request;
      request.set_worker_id(workerId);
      {
        std::lock_guard lock(leasesMutex);
        for (const auto& [id, flag] : held) request.add_lease_ids(id);
      }
      if (request.lease_ids_size() == 0) continue;
      v1::HeartbeatResponse response;
      auto call = context(std::chrono::seconds(5));
      const bool answered = stub->Heartbeat(call.get(), request, &response).ok();
      reachable(answered);      // a long render must not hide a master that went away
      if (!answered) continue;  // retried next beat
      std::lock_guard lock(leasesMutex);
      for (const auto& id : response.stop_lease_ids()) {
        auto it = held.find(id);
        if (it == held.end()) continue;
        it->second->store(true);
        spdlog::info("worker {}: master called off lease {}", workerId, id);
      }
    }
  }

  void failTask(const v1::TaskAssignment& task, const std::string& error) {
    v1::FailTaskRequest request;
    request.set_worker_id(workerId);
    request.set_lease_id(task.lease_id());
    request.set_error(error);
    v1::FailTaskResponse response;
    auto call = context(std::chrono::seconds(10));
    const auto status = stub->FailTask(call.get(), request, &response);
    if (!status.ok()) spdlog::warn("FailTask for {}: {}", task.lease_id(), status.error_message());
  }

  // One attempt to send the tile.
  grpc::Status uploadOnce(const v1::TaskAssignment& task, const std::string& bytes,
                          const v1::TileStatistics* statistics) {
    auto call = context(std::chrono::minutes(2));
    v1::UploadResultResponse response;
    auto writer = stub->UploadResult(call.get(), &response);
    v1::UploadResultRequest message;
    message.set_lease_id(task.lease_id());
    message.set_total_bytes(bytes.size());
    if (statistics) *message.mutable_statistics() = *statistics;
    for (size_t offset = 0; offset < bytes.size(); offset += chunkBytes) {
      message.set_chunk(bytes.substr(offset, chunkBytes));
      if (!writer->Write(message)) break;  // the master answered early; Finish says why
      message.Clear();
    }
    writer->WritesDone();
    return writer->Finish();
  }

  // Sends the tile, again after a pause while the failure is the link's or the master's
  // (unreachable, out of space, out of upload memory) and the lease may still be held. Any
  // other refusal that leaves the lease standing is reported with FailTask at once, so the
  // task does not wait out its lease.
  void upload(const v1::TaskAssignment& task, const std::string& bytes,
              const v1::TileStatistics* statistics, const std::atomic<bool>& stop) {
    RetryPause pause(std::chrono::milliseconds(200), std::chrono::milliseconds(5000));
    for (int attempt = 1;; ++attempt) {
      const grpc::Status status = uploadOnce(task, bytes, statistics);
      if (status.error_code() == grpc::StatusCode::UNAUTHENTICATED)
        throw Unauthenticated("UploadResult: " + status.error_message());
      if (status.ok()) {
        counters.tilesAccepted++;
        return;
      }
      if (isTransient(status.error_code()) && attempt < kUploadAttempts && !stop) {
        counters.uploadRetries++;
        spdlog::warn("worker {}: upload of lease {} failed ({}), sending again in {} ms", workerId,
                     task.lease_id(), status.error_message(), pause.peek().count());
        pause.sleep(stop);
        if (!stop) continue;
      }
      counters.tilesRefused++;
      spdlog::warn("worker {}: tile of lease {} refused: {}", workerId, task.lease_id(),
                   status.error_message());
      // INVALID_ARGUMENT: the master already requeued the task; FAILED_PRECONDITION: the lease
      // is gone. Anything else leaves the lease standing, so hand the task back now.
      if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT &&
          status.error_code() != grpc::StatusCode::FAILED_PRECONDITION && !stop)
        failTask(task, "upload failed: " + status.error_message());
      return;
    }
  }

  void shootRadiosity(const v1::TaskAssignment& task, const v1::Scene& scene,
                      const std::filesystem::path& assetRoot) {
    const auto& shot = task.radiosity();
    if (shot.round_input_hash().empty())
      throw std::runtime_error(fmt::format("radiosity task {}: round {} is no longer running",
                                           task.task_id(), shot.round()));
    const std::string input = cache->bytes(shot.round_input_hash());
    const auto started = Clock::now();
    const std::string partial =
        shooter->shoot(task.scene_hash(), scene, assetRoot, task.frame(), shot, input);
    const auto micros =
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - started).count();
    const auto stop = stopFlag(task.lease_id());
    if (*stop) {
      counters.tilesCancelled++;
      return;
    }
    counters.radiosityPartsShot++;
    spdlog::debug("worker {}: shot radiosity solve {} round {} part {} of {} in {} ms", workerId,
                  shot.solve(), shot.round(), shot.part(), shot.parts(), micros / 1000);
    upload(task, partial, nullptr, *stop);
  }

  // A setup task: the prepared solve and, when the master allows one, a head start: the
  // solve's first rounds shot here, so that a small solve ends without a farm round trip per
  // round.
  void prepareRadiosity(const v1::TaskAssignment& task, const v1::Scene& scene,
                        const std::filesystem::path& assetRoot, const std::atomic<bool>& stop) {
    v1::RadiositySetupResult result;
    result.set_prepared_solve(
        options.backend->prepareRadiosity(task.scene_hash(), scene, assetRoot, task.frame()));
    if (task.radiosity_head_start_ms() > 0 && !stop) {
      const std::string& bytes = result.prepared_solve();
      const radiosity::PreparedSolve prepared =
          radiosity::deserializePreparedSolve(std::vector<uint8_t>(bytes.begin(), bytes.end()));
      if (prepared.needed) {
        const auto started = Clock::now();
        const auto until = started + std::chrono::milliseconds(task.radiosity_head_start_ms());
        try {
          result.set_head_start(shooter->headStart(task.scene_hash(), scene, assetRoot,
                                                   task.frame(), prepared,
                                                   [&] { return !stop && Clock::now() < until; }));
          spdlog::debug(
              "worker {}: shot the first rounds of job {} frame {}'s radiosity solve in {} ms",
              workerId, task.job_id(), task.frame(),
              std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - started)
                  .count());
        } catch (const std::exception& error) {
          // The preparation alone still lets the farm shoot every round.
          spdlog::warn("worker {}: no head start for job {} frame {}'s radiosity solve: {}",
                       workerId, task.job_id(), task.frame(), error.what());
        }
      }
    }
    if (!stop) upload(task, result.SerializeAsString(), nullptr, stop);
  }

  void giveSolution(const v1::TaskAssignment& task) {
    const auto key = std::make_pair(task.scene_hash(), task.frame());
    if (solutionsGiven.count(key)) return;
    const std::string bytes = cache->bytes(task.radiosity_solution_hash());
    auto solution = std::make_shared<radiosity::RadiositySolution>(
        radiosity::deserializeSolution(std::vector<uint8_t>(bytes.begin(), bytes.end())));
    options.backend->useRadiositySolution(task.scene_hash(), task.frame(), std::move(solution));
    solutionsGiven.insert(key);
  }

  // The tile rendered before this one, still being encoded and sent: at most one waits, so a
  // worker holds at most one tile in memory beside the one it renders. Rethrows Unauthenticated.
  std::future<void> sending;

  void finishSending() {
    if (sending.valid()) sending.get();
  }

  // Encodes and uploads a rendered tile, then lets its lease go.
  void sendTile(const v1::TaskAssignment& task, std::shared_ptr<const v1::Scene> scene,
                const ImageBuffer& tile, const TileStatistics& measured, bool pass,
                std::shared_ptr<std::atomic<bool>> stop) {
    try {
      const EncodedExr encoded =
          encodeExr(tile, {task.x0(), task.y0()}, tileWriteOptions(task, *scene));
      v1::TileStatistics statistics;
      statistics.set_relative_error(measured.relativeError);
      statistics.set_samples(measured.samples);
      statistics.set_sample_start(task.sample_start());
      statistics.set_sample_end(task.sample_end());
      statistics.set_pixels_without_estimate(measured.pixelsWithoutEstimate);
      upload(task, encoded.bytes, pass ? &statistics : nullptr, *stop);
    } catch (const Unauthenticated&) {
      release(task.lease_id());
      throw;
    } catch (const std::exception& error) {
      spdlog::error("worker {}: sending tile of task {} of job {} failed: {}", workerId,
                    task.task_id(), task.job_id(), error.what());
      failTask(task, error.what());
    }
    release(task.lease_id());
  }

  void runTask(const v1::TaskAssignment& task) {
    const auto stop = stopFlag(task.lease_id());
    if (*stop) {  // called off while it waited behind the previous task
      counters.tilesCancelled++;
      release(task.lease_id());
      return;
    }
    try {
      const auto scene = cache->scene(task.scene_hash());
      const auto assetRoot = cache->assetRoot(task);
      if (task.has_radiosity()) {
        shootRadiosity(task, *scene, assetRoot);
        release(task.lease_id());
        return;
      }
      if (task.radiosity_setup()) {
        prepareRadiosity(task, *scene, assetRoot, *stop);
        release(task.lease_id());
        return;
      }
      if (!task.radiosity_solution_hash().empty()) giveSolution(task);
      RenderStats stats;
      const auto started = Clock::now();
      const PixelRect rect{task.x0(), task.y0(), task.x1(), task.y1()};
      // A sample pass (adaptive sampling) renders its range and reports the tile's noise.
      const bool pass = task.sample_end() > 0;
      TileStatistics measured;
      ImageBuffer tile =
          pass ? options.backend->renderPass(
                     task.scene_hash(), *scene, assetRoot, task.frame(), rect,
                     SampleRange{task.sample_start(), task.sample_end()}, *stop, stats, measured)
               : options.backend->render(task.scene_hash(), *scene, assetRoot, task.frame(), rect,
                                         *stop, stats);
      const auto micros =
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - started).count();
      if (*stop) {
        counters.tilesCancelled++;
        spdlog::info("worker {}: stopped {} (job {} frame {}) as the master asked", workerId,
                     task.lease_id(), task.job_id(), task.frame());
        release(task.lease_id());
        return;
      }
      counters.tilesRendered++;
      spdlog::debug("worker {}: rendered job {} frame {} tile {},{} in {} ms", workerId,
                    task.job_id(), task.frame(), task.x0(), task.y0(), micros / 1000);
      // The render threads go on with the next tile while this one is encoded and sent.
      finishSending();
      sending = std::async(std::launch::async,
                           [this, task, scene, tile = std::move(tile), measured, pass, stop] {
                             sendTile(task, scene, tile, measured, pass, stop);
                           });
      return;
    } catch (const Unauthenticated&) {
      release(task.lease_id());
      throw;
    } catch (const std::exception& error) {
      spdlog::error("worker {}: task {} of job {} failed: {}", workerId, task.task_id(),
                    task.job_id(), error.what());
      failTask(task, error.what());
    }
    release(task.lease_id());
  }

  void reachable(bool state) {
    if (options.onMasterReachable) options.onMasterReachable(state);
  }

  int run(const std::atomic<bool>& stop) {
    RetryPause pause(std::chrono::milliseconds(100), std::chrono::milliseconds(2000));
    while (!stop) {
      try {
        registerWorker();
        reachable(true);
        pause.reset();  // the master answered: the next outage starts from a short pause
        work(stop);
        return 0;
      } catch (const Unauthenticated& refused) {
        reachable(false);
        spdlog::error("worker: the master refused the worker token: {}", refused.what());
        return 2;
      } catch (const std::exception& error) {
        reachable(false);
        // The master is down or restarting: try again, a little later each time.
        spdlog::warn("worker: {}; retrying in {} ms", error.what(), pause.peek().count());
        pause.sleep(stop);
      }
    }
    return 0;
  }

  void work(const std::atomic<bool>& stop) {
    WorkEnded done;
    std::thread heartbeats([&] { heartbeatLoop(stop, done); });
    struct JoinOnExit {
      WorkEnded& done;
      std::thread& thread;
      ~JoinOnExit() {
        {
          std::lock_guard lock(done.mutex);
          done.ended = true;
        }
        done.changed.notify_all();
        thread.join();
      }
    } joinOnExit{done, heartbeats};
    // The last tile is sent before the heartbeats stop (its lease is beaten until then), however
    // the loop ends; an exception of its own is rethrown only when the loop ended normally.
    struct SendOnExit {
      Impl& worker;
      ~SendOnExit() {
        if (!worker.sending.valid()) return;
        try {
          worker.sending.get();
        } catch (const std::exception&) {
        }
      }
    } sendOnExit{*this};
    std::future<std::optional<v1::TaskAssignment>> next;
    while (!stop) {
      std::optional<v1::TaskAssignment> task = next.valid() ? next.get() : leaseOne();
      // A refusal met while sending the last tile (the worker token revoked) ends the work now,
      // not when the next tile is done.
      if (sending.valid() &&
          sending.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        try {
          sending.get();
        } catch (const Unauthenticated&) {
          if (task) release(task->lease_id());
          throw;
        }
      }
      if (!task) continue;
      // Overlap: the next lease is requested while this task renders and uploads.
      if (options.prefetch) next = std::async(std::launch::async, [this] { return leaseOne(); });
      runTask(*task);
    }
    finishSending();
    if (next.valid()) {
      // A task leased after stop was asked is handed back with FailTask, so another worker can
      // take it at once; the master counts that as one of the task's attempts.
      try {
        if (auto pending = next.get()) {
          failTask(*pending, "worker stopping");
          release(pending->lease_id());
        }
      } catch (const std::exception&) {
      }
    }
  }
};

FarmWorker::FarmWorker(WorkerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options), counters_)) {}

FarmWorker::~FarmWorker() = default;

int FarmWorker::run(const std::atomic<bool>& stop) {
  return impl_->run(stop);
}

}  // namespace tessera::node
