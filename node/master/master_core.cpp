#include "node/master/master_core.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <set>

#include "node/common/invalid_job.h"
#include "node/common/radiosity_problem.h"
#include "node/master/job_resolution.h"
#include "renderer/frame_renderer.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_io/png_preview.h"
#include "renderer/radiosity/solution_serialization.h"
#include "renderer/radiosity_bridge.h"
#include "renderer/render_plan.h"
#include "renderer/util/confined_path.h"
#include "scheduler/secure_random.h"

namespace tessera::node {
namespace {

std::filesystem::path databasePath(const MasterOptions& options) {
  if (options.dataDirectory.empty()) throw std::runtime_error("master: no data directory given");
  std::filesystem::create_directories(options.dataDirectory);
  return options.throwawayState ? ":memory:" : options.dataDirectory / "jobs.db";
}

std::shared_ptr<const scheduler::FileOps> spoolFileOps(const MasterOptions& options) {
  if (options.spoolFileOps) return options.spoolFileOps;
  if (options.throwawayState) return std::make_shared<scheduler::UnsyncedFileOps>();
  return std::make_shared<scheduler::FileOps>();
}

v1::TileCompression compressionOf(const scheduler::JobRecord& job) {
  return job.spec.compression();
}

MasterOptions withDefaults(MasterOptions options) {
  // The housekeeper ticks every 100 ms; two seconds without a tick is the master's own stall.
  if (options.scheduling.stallThresholdMs == 0) options.scheduling.stallThresholdMs = 2000;
  return options;
}

}  // namespace

MasterCore::MasterCore(MasterOptions options, const scheduler::Clock& clock)
    : options_(withDefaults(std::move(options))),
      clock_(clock),
      store_(databasePath(options_)),
      scheduler_(clock, &store_, options_.scheduling),
      spool_(options_.dataDirectory / "spool", spoolFileOps(options_)),
      intake_(scheduler_, spool_),
      assembler_(options_.outputRoot, spool_),
      uploadBudget_(options_.limits.maxInFlightUploadBytes),
      outputs_(options_.outputRoot),
      assetStore_(options_.dataDirectory / "assets", options_.limits.maxAssetBytes,
                  options_.limits.maxAssetStoreBytes),
      radiosity_(scheduler_, blobs_, options_.dataDirectory, options_.throwawayState) {
  std::filesystem::create_directories(options_.outputRoot);
  radiosity_.setSnapshotWriter(
      [this](const scheduler::JobRecord& job, int frame, const std::string& bytes, int64_t shots) {
        writeRadiositySnapshot(job, frame, bytes, shots);
      });
  scheduler_.restore();
  if (const int removed = spool_.removeTemporaries())
    spdlog::info("removed {} partly written spool file(s) of an earlier run", removed);
  releaseEndedJobs();
  for (const auto& status : scheduler_.list(false)) {
    const scheduler::JobRecord job = scheduler_.job(status.job_id());
    try {
      JobFiles files = publishJobFiles(job);
      {
        std::lock_guard lock(mutex_);
        jobFiles_[job.id] = std::move(files);
      }
    } catch (const std::exception& error) {
      // The job's assets changed or vanished while the master was down; its tiles will fail.
      spdlog::error("resuming job {}: {}", job.id, error.what());
    }
    try {
      radiosity_.open(job, assetHashesOf(job.id));
    } catch (const std::exception& error) {
      // Its tiles wait for a solve that cannot go on: the job ends here, with the reason.
      spdlog::error("resuming job {}: radiosity: {}", job.id, error.what());
      scheduler_.failJob(job.id, std::string("radiosity: ") + error.what());
    }
    spdlog::info("resumed job {} ({} of {} tiles done)", job.id, status.tiles_done(),
                 status.tiles_total());
  }
}

std::filesystem::path MasterCore::assetRootOf(const scheduler::JobRecord& job) const {
  if (job.spec.uploaded_assets_size() == 0)
    return confinedPath(options_.assetRoot, job.spec.asset_root(), "spec.asset_root");
  if (!job.spec.asset_root().empty())
    throw InvalidJob("spec.asset_root", "must be empty when spec.uploaded_assets is given");
  constexpr int kMaxUploadedAssets = 10000;
  if (job.spec.uploaded_assets_size() > kMaxUploadedAssets)
    throw InvalidJob(
        "spec.uploaded_assets",
        fmt::format("{} files, at most {}", job.spec.uploaded_assets_size(), kMaxUploadedAssets));
  try {
    return assetStore_.layout(job.spec.uploaded_assets());
  } catch (const UploadRefused& refused) {
    const std::string message = refused.what();
    const auto colon = message.find(": ");
    throw InvalidJob(message.substr(0, colon), message.substr(colon + 2));
  }
}

MasterCore::JobFiles MasterCore::publishJobFiles(const scheduler::JobRecord& job) {
  JobFiles files;
  const auto assetRoot = assetRootOf(job);
  files.assets = collectSceneAssets(job.spec.scene(), assetRoot, &scanCache_);
  for (const auto& asset : files.assets) blobs_.addFile(asset.contentHash, assetRoot, asset.path);
  files.sceneHash = blobs_.addBytes(job.spec.scene().SerializeAsString());
  return files;
}

namespace {

std::vector<AssetHash> assetHashes(const std::vector<SceneAsset>& assets) {
  std::vector<AssetHash> hashes;
  for (const auto& asset : assets) hashes.push_back({asset.path, asset.contentHash});
  return hashes;
}

}  // namespace

std::vector<AssetHash> MasterCore::assetHashesOf(const std::string& jobId) const {
  std::lock_guard lock(mutex_);
  auto files = jobFiles_.find(jobId);
  return files == jobFiles_.end() ? std::vector<AssetHash>{} : assetHashes(files->second.assets);
}

std::string MasterCore::submit(const v1::JobSpec& spec) {
  scheduler::JobRecord job = resolveJob(spec, options_.limits);
  // Output directories must be creatable inside the output root before the job is accepted.
  confinedPath(options_.outputRoot, spec.output_pattern(), "spec.output_pattern");
  checkOutputLocation(options_.outputRoot, job);
  if (!spec.radiosity_snapshots().empty())
    confinedPath(options_.outputRoot, spec.radiosity_snapshots(), "spec.radiosity_snapshots");
  // Assets are read and hashed before the lock: a large texture must not hold up the leases and
  // assignments of other jobs meanwhile (assignment() takes this lock). Frames are grouped by
  // radiosity solve from the scene and those hashes; no frame is built here.
  JobFiles files = publishJobFiles(job);
  auto releaseFiles = [&] {
    blobs_.release(files.sceneHash);
    for (const auto& asset : files.assets) blobs_.release(asset.contentHash);
  };
  try {
    job.radiositySolves =
        groupRadiosityFrames(job.spec.scene(), assetHashes(files.assets), job.frameList()).solves;
  } catch (...) {
    releaseFiles();
    throw;
  }
  std::string id;
  {
    std::lock_guard lock(mutex_);
    try {
      id = scheduler_.submit(std::move(job));
    } catch (...) {
      releaseFiles();
      throw;
    }
    jobFiles_[id] = std::move(files);
  }
  try {
    radiosity_.open(scheduler_.job(id), assetHashesOf(id));
  } catch (const std::exception& error) {
    spdlog::error("job {}: radiosity: {}", id, error.what());
    scheduler_.failJob(id, std::string("radiosity: ") + error.what());
  }
  return id;
}

bool MasterCore::advanceRadiosity() {
  return radiosity_.advance();
}

void MasterCore::acceptRadiosity(const scheduler::Task& task, const std::string& leaseId,
                                 const std::string& bytes) {
  radiosity_.accept(task, leaseId, bytes);
}

v1::JobStatus MasterCore::status(const std::string& jobId) const {
  v1::JobStatus status = scheduler_.status(jobId);
  radiosity_.addStatus(status);
  return status;
}

void MasterCore::addRadiosityStatus(v1::JobStatus& status) const {
  radiosity_.addStatus(status);
}

void MasterCore::writeRadiositySnapshot(const scheduler::JobRecord& job, int frame,
                                        const std::string& solutionBytes, int64_t shots) {
  auto solution = std::make_shared<radiosity::RadiositySolution>(radiosity::deserializeSolution(
      std::vector<uint8_t>(solutionBytes.begin(), solutionBytes.end())));
  auto build = buildFrame(job.spec.scene(), assetRootOf(job), frame);
  RenderPlan plan =
      planFrame(job.spec.scene(), frame, summarizeGeometry(job.spec.scene(), build->geometry));
  auto view = radiosityViewOf(*build, plan, std::move(solution));
  // The radiosity view itself, whatever integrator the frames use.
  plan.integrator = IntegratorKind::kRadiosity;
  const PreparedFrame prepared(std::move(build), std::move(plan), std::move(view));
  const ImageBuffer image = renderFrame(prepared, static_cast<int>(prepared.settings().tileSize));
  const auto directory =
      confinedPath(options_.outputRoot, job.spec.radiosity_snapshots(), "spec.radiosity_snapshots");
  std::filesystem::create_directories(directory);
  const auto base = directory / fmt::format("frame{:04d}_shots{:07d}", frame, shots);
  ExrWriteOptions exr;
  exr.pixelType = ExrPixelType::Float;
  writeExrFile(base.string() + ".exr", image, exr);
  writePngPreview(base.string() + ".png", image, DisplayMapping{});
  spdlog::info("job {}: radiosity snapshot after {} shots: {}.png", job.id, shots, base.string());
}

std::string MasterCore::registerWorker(const v1::RegisterWorkerRequest& request) {
  const std::string id = "w-" + scheduler::secureRandomHex(8);
  spdlog::info("worker {} registered: {} with {} threads, {} MiB", id, request.hostname(),
               request.threads(), request.memory_bytes() >> 20);
  workers_.registered(id, request, clock_.nowMs());
  return id;
}

bool MasterCore::jobNeedsBlob(const std::string& jobId, const std::string& contentHash) const {
  {
    std::lock_guard lock(mutex_);
    auto files = jobFiles_.find(jobId);
    if (files == jobFiles_.end()) return false;
    if (files->second.sceneHash == contentHash) return true;
    for (const auto& asset : files->second.assets)
      if (asset.contentHash == contentHash) return true;
  }
  // Asked without our lock held: the solves take their own.
  return radiosity_.jobNeedsBlob(jobId, contentHash);
}

v1::TaskAssignment MasterCore::assignment(const scheduler::LeaseGrant& grant) const {
  const scheduler::JobRecord job = scheduler_.job(grant.task.jobId);
  v1::TaskAssignment task;
  task.set_lease_id(grant.lease.id);
  task.set_job_id(grant.task.jobId);
  task.set_task_id(grant.task.id);
  task.set_frame(grant.task.frame);
  task.set_x0(grant.task.x0);
  task.set_y0(grant.task.y0);
  task.set_x1(grant.task.x1);
  task.set_y1(grant.task.y1);
  {
    std::lock_guard lock(mutex_);
    auto files = jobFiles_.find(job.id);
    if (files != jobFiles_.end()) {
      task.set_scene_hash(files->second.sceneHash);
      for (const auto& asset : files->second.assets) {
        auto* ref = task.add_assets();
        ref->set_path(asset.path);
        ref->set_content_hash(asset.contentHash);
        ref->set_size(asset.size);
      }
    }
  }
  task.set_pixel_type(job.spec.scene().render().output().pixel_type());
  if (job.spec.has_adaptive() && grant.task.kind == scheduler::TaskKind::Tile) {
    // A sample pass: its range, and float pixels since the master merges the passes.
    task.set_sample_start(grant.task.sampleStart);
    task.set_sample_end(grant.task.sampleEnd);
    task.set_pixel_type(v1::PIXEL_FLOAT);
  }
  task.set_compression(compressionOf(job));
  task.set_deadline_unix_ms(grant.lease.deadlineMs);
  radiosity_.fillAssignment(grant.task, task);
  return task;
}

bool MasterCore::assembleNextFrame() {
  auto assembly = scheduler_.takeAssembly();
  if (!assembly) return false;
  try {
    const scheduler::JobRecord job = scheduler_.job(assembly->jobId);
    // Real time, whatever clock schedules: this measures the master's disk and CPU.
    const auto start = std::chrono::steady_clock::now();
    const std::string output =
        assembler_.assemble(job, *assembly, scheduler_.tilesOfFrame(job.id, assembly->frame));
    metrics_.frameAssembled(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    scheduler_.finishAssembly(assembly->id, output);
    spdlog::info("job {} frame {} assembled into {}", job.id, assembly->frame, output);
    if (scheduler_.status(job.id).state() == v1::JOB_DONE) spool_.removeJob(job.id);
  } catch (const scheduler::TilesToRedo& redo) {
    spdlog::warn("{}; rendering them again", redo.what());
    scheduler_.redoTiles(assembly->id, redo.taskIds, redo.what());
  } catch (const std::exception& error) {
    spdlog::error("assembling frame {} of job {}: {}", assembly->frame, assembly->jobId,
                  error.what());
    scheduler_.failAssembly(assembly->id, error.what());
  }
  return true;
}

v1::JobStatus MasterCore::retry(const std::string& jobId) {
  // Files first, so that no task is leased without its scene; the ended-job tidy waits meanwhile.
  std::lock_guard retrying(endedJobsMutex_);
  const scheduler::JobRecord job = scheduler_.job(jobId);  // throws JobNotFound
  publishJobFilesIfReleased(job);
  const v1::JobStatus status = scheduler_.retry(jobId);
  try {
    radiosity_.open(job, assetHashesOf(jobId));  // resumes a closed solve where it stopped
  } catch (const std::exception& error) {
    spdlog::error("retrying job {}: radiosity: {}", jobId, error.what());
    scheduler_.failJob(jobId, std::string("radiosity: ") + error.what());
  }
  spdlog::info("job {} retried ({} of {} tiles done)", jobId, status.tiles_done(),
               status.tiles_total());
  return status;
}

int MasterCore::requeue(const std::string& jobId, const scheduler::RequeueTarget& target) {
  // As for a retry: a done job let go of its files, and its tasks must not be leased without.
  std::lock_guard requeueing(endedJobsMutex_);
  const scheduler::JobRecord job = scheduler_.job(jobId);  // throws JobNotFound
  if (job.state == v1::JOB_DONE) {
    publishJobFilesIfReleased(job);
    // Its solves' solutions again, so that the requeued tiles shade with them.
    try {
      radiosity_.open(job, assetHashesOf(jobId));
    } catch (const std::exception& error) {
      spdlog::error("requeueing in job {}: radiosity: {}", jobId, error.what());
    }
  }
  const int requeued = scheduler_.requeue(jobId, target);
  spdlog::info("job {}: {} tile(s) requeued", jobId, requeued);
  return requeued;
}

void MasterCore::publishJobFilesIfReleased(const scheduler::JobRecord& job) {
  {
    std::lock_guard lock(mutex_);
    if (jobFiles_.count(job.id) > 0) return;
  }
  try {
    JobFiles files = publishJobFiles(job);
    std::lock_guard lock(mutex_);
    jobFiles_[job.id] = std::move(files);
  } catch (const std::exception& error) {
    // Its tiles will fail and say why; the job's attempt limit decides.
    spdlog::error("publishing the files of job {} again: {}", job.id, error.what());
  }
}

void MasterCore::forgetOldJobs() {
  std::lock_guard tidying(endedJobsMutex_);
  const std::vector<std::string> forgotten = scheduler_.forgetEndedJobs(options_.keepEndedJobs);
  if (forgotten.empty()) return;
  for (const auto& id : forgotten) {
    dropJobFiles(id);
    radiosity_.forget(id);
  }
  spdlog::info("forgot {} ended job(s), oldest first (keeping {})", forgotten.size(),
               options_.keepEndedJobs);
}

void MasterCore::dropJobFiles(const std::string& jobId) {
  spool_.removeJob(jobId);
  radiosity_.close(jobId);
  std::lock_guard lock(mutex_);
  auto files = jobFiles_.find(jobId);
  if (files == jobFiles_.end()) return;
  blobs_.release(files->second.sceneHash);
  for (const auto& asset : files->second.assets) blobs_.release(asset.contentHash);
  jobFiles_.erase(files);
}

void MasterCore::releaseEndedJobs() {
  // A retried job publishes its files again, and renders again the tiles of its unfinished
  // frames (the assembly finds them missing), so no ended job needs its spool or its blobs.
  std::lock_guard tidying(endedJobsMutex_);
  std::set<std::string> candidates;
  for (const std::string& jobId : spool_.jobs()) candidates.insert(jobId);
  {
    std::lock_guard lock(mutex_);
    for (const auto& [jobId, files] : jobFiles_) candidates.insert(jobId);
  }
  for (const std::string& jobId : candidates) {
    try {
      const v1::JobState state = scheduler_.status(jobId).state();
      if (state != v1::JOB_DONE && state != v1::JOB_CANCELLED && state != v1::JOB_FAILED) continue;
    } catch (const scheduler::JobNotFound&) {
    }
    dropJobFiles(jobId);
  }
}

}  // namespace tessera::node
