// The cluster verbs: `tessera master`, `tessera worker`, `tessera
// submit|status|watch|cancel|retry|fetch` (job control: job_control_commands.cpp).
#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>

#include "node/cli/adaptive_options.h"
#include "node/cli/asset_upload.h"
#include "node/cli/client_options.h"
#include "node/cli/commands.h"
#include "node/cli/farm_client.h"
#include "node/cli/frame_spec.h"
#include "node/cli/json_output.h"
#include "node/cli/output_fetch.h"
#include "node/cli/render_options.h"
#include "node/cli/task_listing.h"
#include "node/master/master_server.h"
#include "node/worker/farm_worker.h"
#include "node/worker/worker_health.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

// SIGINT/SIGTERM are blocked in every thread and taken by sigwait, so a signal shuts a role
// down in order instead of killing it mid-write.
sigset_t blockStopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

int waitForStopSignal(sigset_t signals) {
  int received = 0;
  sigwait(&signals, &received);
  spdlog::info("received signal {}, shutting down", received);
  return received;
}

void writePortFile(const std::string& file, int port) {
  if (file.empty()) return;
  const std::string temporary = file + ".tmp";
  {
    std::ofstream stream(temporary);
    stream << port << "\n";
  }
  std::filesystem::rename(temporary, file);  // readers never see a half-written port
}

struct MasterArgs {
  std::string listen = "127.0.0.1:7070";
  std::string data = "tessera-data";
  std::string outputRoot = ".";
  std::string assetRoot = ".";
  std::string clientToken, workerToken;
  std::string tlsCert, tlsKey;
  std::string portFile;
  double leaseSeconds = 15;
  uint32_t heartbeatMs = 2000;
  uint32_t keepEndedJobs = 1000;
  std::string metricsListen;
  bool metricsNoAuth = false;
  std::string monitorListen;
};

void registerMaster(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<MasterArgs>();
  CLI::App* cmd = app.add_subcommand("master", "Run a farm master (job API and worker API)");
  cmd->add_option("--listen", args->listen, "HOST:PORT to listen on (port 0: any free port)")
      ->capture_default_str();
  cmd->add_option("--data", args->data, "Directory of the job store and tile spool")
      ->capture_default_str();
  cmd->add_option("--output-root", args->outputRoot, "Every job output is confined to it")
      ->capture_default_str();
  cmd->add_option("--asset-root", args->assetRoot, "Every job's assets are confined to it")
      ->capture_default_str();
  cmd->add_option("--client-token", args->clientToken, "Token clients must send")
      ->envname("TESSERA_CLIENT_TOKEN")
      ->required();
  cmd->add_option("--worker-token", args->workerToken, "Token workers must send")
      ->envname("TESSERA_WORKER_TOKEN")
      ->required();
  cmd->add_option("--tls-cert", args->tlsCert, "PEM certificate: serve TLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tls-key", args->tlsKey, "PEM private key for --tls-cert")
      ->check(CLI::ExistingFile);
  cmd->add_option("--port-file", args->portFile, "Write the port listened on to this file");
  cmd->add_option("--lease-seconds", args->leaseSeconds, "Lease duration")->capture_default_str();
  cmd->add_option("--heartbeat-ms", args->heartbeatMs, "Heartbeat interval asked of workers")
      ->capture_default_str();
  cmd->add_option("--keep-ended-jobs", args->keepEndedJobs,
                  "Ended jobs remembered for status and retry; older ones are forgotten")
      ->capture_default_str();
  cmd->add_option("--metrics-listen", args->metricsListen,
                  "HOST:PORT to serve Prometheus /metrics on (needs the client token as "
                  "Authorization: Bearer); off by default");
  cmd->add_flag("--metrics-no-auth", args->metricsNoAuth,
                "Serve /metrics without the client token");
  cmd->add_option("--monitor-listen", args->monitorListen,
                  "HOST:PORT to serve the web monitor on (sign in with the client token); off by "
                  "default");
  cmd->callback([args, &exitCode] {
    if (args->metricsNoAuth && args->metricsListen.empty())
      throw CLI::ValidationError("--metrics-no-auth", "needs --metrics-listen");
    if (args->tlsCert.empty() != args->tlsKey.empty())
      throw CLI::ValidationError("--tls-cert/--tls-key", "give both or neither");
    if (!(args->leaseSeconds > 0)) throw CLI::ValidationError("--lease-seconds", "must be > 0");
    const sigset_t signals = blockStopSignals();
    MasterOptions options;
    options.listenAddress = args->listen;
    options.dataDirectory = args->data;
    options.outputRoot = std::filesystem::absolute(args->outputRoot);
    options.assetRoot = std::filesystem::absolute(args->assetRoot);
    options.clientToken = args->clientToken;
    options.workerToken = args->workerToken;
    if (!args->tlsCert.empty()) options.tls = TlsFiles{args->tlsCert, args->tlsKey};
    options.scheduling.leaseDurationMs = static_cast<int64_t>(args->leaseSeconds * 1000);
    options.heartbeatIntervalMs = args->heartbeatMs;
    options.keepEndedJobs = args->keepEndedJobs;
    options.metricsListen = args->metricsListen;
    options.metricsNoAuth = args->metricsNoAuth;
    options.monitorListen = args->monitorListen;
    MasterServer master(options);
    writePortFile(args->portFile, master.port());
    waitForStopSignal(signals);
    master.shutdown();
    exitCode = 0;
  });
}

struct WorkerArgs {
  std::string master;
  std::string token;
  std::string tlsCa;
  std::string cache;
  std::string healthListen;
  int threads = 0;
  bool verbose = false;
};

void registerWorker(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<WorkerArgs>();
  CLI::App* cmd = app.add_subcommand("worker", "Run a farm worker that renders tiles for a master");
  cmd->add_option("--master", args->master, "Master HOST:PORT")->required();
  cmd->add_option("--token", args->token, "Worker token")
      ->envname("TESSERA_WORKER_TOKEN")
      ->required();
  cmd->add_option("--tls-ca", args->tlsCa, "PEM root certificate: connect with TLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--threads", args->threads, "Render threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--cache", args->cache, "Scene and asset cache directory");
  cmd->add_option("--health-listen", args->healthListen,
                  "HOST:PORT for the grpc.health.v1 service: \"\" and \"readiness\" SERVING while "
                  "registered with the master, \"liveness\" while running (default: none)");
  cmd->add_flag("--verbose", args->verbose, "Log every tile rendered");
  cmd->callback([args, &exitCode] {
    if (args->verbose) spdlog::set_level(spdlog::level::debug);
    const sigset_t signals = blockStopSignals();
    std::unique_ptr<WorkerHealth> health;
    if (!args->healthListen.empty()) health = std::make_unique<WorkerHealth>(args->healthListen);
    WorkerOptions options;
    options.masterAddress = args->master;
    options.token = args->token;
    options.rootCertificate = args->tlsCa;
    options.threads = args->threads;
    options.cacheDirectory = args->cache;
    if (health) options.onMasterReachable = [&health](bool up) { health->setMasterReachable(up); };
    FarmWorker worker(options);
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
      waitForStopSignal(signals);
      stop = true;
    });
    exitCode = worker.run(stop);
    if (!stop) pthread_kill(stopper.native_handle(), SIGTERM);  // run() ended on its own
    stopper.join();
  });
}

int exitCodeOf(const v1::JobStatus& status) {
  return status.state() == v1::JOB_DONE ? 0 : 1;
}

// One line per event: the described status, or with `json` the JobStatus as JSON.
v1::JobStatus watchAndPrint(FarmClient& client, const std::string& jobId, bool json = false) {
  return client.watch(jobId, 1000, [json](const v1::JobStatus& status) {
    std::printf("%s\n", json ? toJson(status).c_str() : describeStatus(status).c_str());
    std::fflush(stdout);
  });
}

void printFetchReport(const FetchReport& report) {
  std::printf("%d fetched, %d already present (%llu bytes in %llu chunks)\n", report.fetched,
              report.skipped, static_cast<unsigned long long>(report.bytesReceived),
              static_cast<unsigned long long>(report.chunks));
  std::fflush(stdout);
}

const CLI::Validator kFetchDirectory(
    [](const std::string& directory) { return fetchDirectoryProblem(directory); }, "DIR");

void registerFetch(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto jobId = std::make_shared<std::string>();
  auto directory = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "fetch", "Copy a job's finished frames and previews from the master, verified by hash");
  addClientOptions(cmd, *args);
  cmd->add_option("job", *jobId, "Job id")->required();
  cmd->add_option("-o,--output", *directory, "Directory to write them into (their output paths)")
      ->required()
      ->check(kFetchDirectory);
  cmd->callback([args, jobId, directory, &exitCode] {
    FarmClient client = makeClient(*args);
    printFetchReport(fetchJobOutputs(client, *jobId, *directory));
    exitCode = 0;
  });
}

struct SubmitArgs {
  ClientArgs client;
  std::string scene;
  std::string output;
  std::string assetRoot;
  std::string name;
  std::string frames;
  RenderOverrides overrides;  // the scene and quality flags of `tessera render`
  AdaptiveOptions adaptive;
  std::optional<double> fps, shutterOpen, shutterClose;
  uint32_t priority = 1;
  std::string compression = "zip";
  bool watch = false;
  bool json = false;
  bool noPreview = false;
  std::string fetch;  // with --watch: where the finished frames go
  std::string radiositySnapshots;
};

void registerSubmit(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<SubmitArgs>();
  CLI::App* cmd = app.add_subcommand("submit", "Submit a scene to a farm master as a job");
  addClientOptions(cmd, args->client);
  cmd->add_option("scene", args->scene, "Scene file (.txtpb, .json, .obj)")->required();
  cmd->add_option("-o,--output", args->output,
                  "Output pattern relative to the master's output root (shot.####.exr)")
      ->required();
  cmd->add_option("--asset-root", args->assetRoot,
                  "Take the scene's files from this directory on the master, relative to its "
                  "asset root ('.': the root), instead of uploading them from the scene's "
                  "directory");
  cmd->add_option("--name", args->name, "Job name (default: the scene file name)");
  cmd->add_option("--frames", args->frames,
                  "Frames: 1-100, 1-100x5 (every 5th), 1,5,9, 1-10,20-30x2");
  addRenderOverrideFlags(*cmd, args->overrides);
  addAdaptiveFlags(*cmd, args->adaptive);
  cmd->add_option("--fps", args->fps, "Frames per second");
  cmd->add_option("--shutter-open", args->shutterOpen, "Shutter open, seconds after frame start");
  cmd->add_option("--shutter-close", args->shutterClose, "Shutter close, seconds");
  cmd->add_option("--priority", args->priority, "Fair-share weight 1..100")->capture_default_str();
  cmd->add_option("--compression", args->compression, "Tile compression: zip, piz or none")
      ->check(CLI::IsMember({"zip", "piz", "none"}))
      ->capture_default_str();
  cmd->add_flag("--watch", args->watch, "Follow the job until it ends");
  cmd->add_flag("--json", args->json, "With --watch: every event as one line of JSON (JobStatus)");
  cmd->add_flag("--no-preview", args->noPreview, "Do not write PNG previews");
  cmd->add_option("--fetch", args->fetch,
                  "With --watch: copy the finished frames and previews into this directory")
      ->check(kFetchDirectory);
  cmd->add_option("--radiosity-snapshots", args->radiositySnapshots,
                  "Directory under the master's output root for the radiosity view after every "
                  "merged round (EXR and PNG)");
  cmd->callback([args, &exitCode] {
    if (!args->fetch.empty() && !args->watch)
      throw CLI::ValidationError("--fetch", "needs --watch (the frames are fetched once done)");
    v1::JobSpec spec;
    *spec.mutable_scene() = loadSceneFile(args->scene);
    try {
      applyOverrides(args->overrides, *spec.mutable_scene());
      if (auto adaptive = adaptiveSampling(args->adaptive)) *spec.mutable_adaptive() = *adaptive;
    } catch (const std::invalid_argument&) {
      exitCode = 2;
      throw;
    }
    spec.set_name(args->name.empty() ? std::filesystem::path(args->scene).filename().string()
                                     : args->name);
    spec.set_output_pattern(args->output);
    spec.set_asset_root(args->assetRoot);
    if (!args->frames.empty()) {
      try {
        for (int frame : parseFrameSpec(args->frames)) spec.add_frames(frame);
      } catch (const std::invalid_argument& bad) {
        throw CLI::ValidationError("--frames", bad.what());
      }
    }
    if (args->fps) spec.set_fps(*args->fps);
    if (args->shutterOpen) spec.set_shutter_open(*args->shutterOpen);
    if (args->shutterClose) spec.set_shutter_close(*args->shutterClose);
    spec.set_priority(args->priority);
    spec.set_compression(args->compression == "piz"    ? v1::TILE_COMPRESSION_PIZ
                         : args->compression == "none" ? v1::TILE_COMPRESSION_NONE
                                                       : v1::TILE_COMPRESSION_ZIP);
    spec.set_write_preview(!args->noPreview);
    spec.set_radiosity_snapshots(args->radiositySnapshots);
    FarmClient client = makeClient(args->client);
    if (args->assetRoot.empty()) {
      // The scene's files go up from here, only those the master lacks.
      UploadReport uploaded;
      for (auto& asset :
           uploadSceneAssets(client, spec.scene(),
                             std::filesystem::absolute(args->scene).parent_path(), &uploaded))
        *spec.add_uploaded_assets() = std::move(asset);
      if (uploaded.files > 0)
        std::fprintf(stderr,
                     "%d scene file(s): %d uploaded (%llu bytes), %d already on the master\n",
                     uploaded.files, uploaded.uploaded,
                     static_cast<unsigned long long>(uploaded.bytesUploaded),
                     uploaded.files - uploaded.uploaded);
    }
    const std::string id = client.submit(spec);
    std::printf("%s\n", id.c_str());
    std::fflush(stdout);
    if (!args->watch) {
      exitCode = 0;
      return;
    }
    exitCode = exitCodeOf(watchAndPrint(client, id, args->json));
    if (exitCode == 0 && !args->fetch.empty())
      printFetchReport(fetchJobOutputs(client, id, args->fetch));
  });
}

void registerStatus(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto jobId = std::make_shared<std::string>();
  auto all = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  auto tasks = std::make_shared<bool>(false);
  auto troubled = std::make_shared<bool>(false);
  auto frame = std::make_shared<std::optional<int>>();
  CLI::App* cmd = app.add_subcommand("status", "Show one job, or every unfinished job");
  addClientOptions(cmd, *args);
  cmd->add_option("job", *jobId, "Job id (default: list jobs)");
  cmd->add_flag("--all", *all, "Also list finished jobs");
  cmd->add_flag(
      "--json", *json,
      "JSON: the JobStatus (with --tasks the ListTasksResponse), or one JobStatus a line");
  cmd->add_flag("--tasks", *tasks,
                "With a job: every task with its state, attempts, history and stored errors");
  cmd->add_flag("--troubled", *troubled, "With --tasks: only tasks that failed or were retried");
  cmd->add_option("--frame", *frame, "With --tasks: only this frame's tasks");
  cmd->callback([args, jobId, all, json, tasks, troubled, frame, &exitCode] {
    if ((*tasks || *troubled || *frame) && jobId->empty())
      throw CLI::ValidationError("--tasks", "give the job whose tasks to show");
    if ((*troubled || *frame) && !*tasks)
      throw CLI::ValidationError("--troubled/--frame", "only with --tasks");
    FarmClient client = makeClient(*args);
    if (*tasks) {
      const v1::ListTasksResponse listing = client.tasks(*jobId, *frame, *troubled);
      std::printf("%s\n", *json ? toJson(listing).c_str() : describeTasks(listing).c_str());
    } else if (!jobId->empty()) {
      const v1::JobStatus status = client.status(*jobId);
      std::printf("%s\n", *json ? toJson(status).c_str() : describeStatus(status).c_str());
    } else {
      for (const auto& status : client.list(*all))
        std::printf("%s\n", *json ? toJson(status).c_str() : describeStatus(status).c_str());
    }
    exitCode = 0;
  });
}

void registerWatch(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto jobId = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("watch", "Follow a job's progress until it ends");
  addClientOptions(cmd, *args);
  cmd->add_option("job", *jobId, "Job id")->required();
  cmd->add_flag("--json", *json, "Every event as one line of JSON (JobStatus)");
  cmd->callback([args, jobId, json, &exitCode] {
    FarmClient client = makeClient(*args);
    exitCode = exitCodeOf(watchAndPrint(client, *jobId, *json));
  });
}

void registerCancel(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto jobId = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("cancel", "Cancel a job");
  addClientOptions(cmd, *args);
  cmd->add_option("job", *jobId, "Job id")->required();
  cmd->callback([args, jobId, &exitCode] {
    FarmClient client = makeClient(*args);
    std::printf("%s\n", describeStatus(client.cancel(*jobId)).c_str());
    exitCode = 0;
  });
}

void registerRetry(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto jobId = std::make_shared<std::string>();
  auto watch = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "retry", "Put a failed or cancelled job back to work (finished tiles are kept)");
  addClientOptions(cmd, *args);
  cmd->add_option("job", *jobId, "Job id")->required();
  cmd->add_flag("--watch", *watch, "Follow the job until it ends");
  cmd->callback([args, jobId, watch, &exitCode] {
    FarmClient client = makeClient(*args);
    std::printf("%s\n", describeStatus(client.retry(*jobId)).c_str());
    std::fflush(stdout);
    exitCode = *watch ? exitCodeOf(watchAndPrint(client, *jobId)) : 0;
  });
}

}  // namespace

void registerFarmCommands(CLI::App& app, int& exitCode) {
  registerMaster(app, exitCode);
  registerWorker(app, exitCode);
  registerSubmit(app, exitCode);
  registerStatus(app, exitCode);
  registerWatch(app, exitCode);
  registerCancel(app, exitCode);
  registerRetry(app, exitCode);
  registerFetch(app, exitCode);
}

}  // namespace tessera::node
