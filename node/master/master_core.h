#pragma once
// The master's state behind both gRPC services: the scheduler and its store, the tile spool,
// intake and assembly, and the blobs workers fetch. No gRPC types here, so it is testable alone.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "node/common/blob_store.h"
#include "node/master/asset_store.h"
#include "node/master/byte_budget.h"
#include "node/master/farm_metrics.h"
#include "node/master/job_outputs.h"
#include "node/master/master_options.h"
#include "node/master/radiosity_solves.h"
#include "node/master/scene_assets.h"
#include "node/master/worker_registry.h"
#include "scheduler/frame_assembler.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"
#include "scheduler/tile_intake.h"
#include "scheduler/tile_spool.h"
#include "tessera/v1/farm.pb.h"

namespace tessera::node {

class MasterCore {
 public:
  // Opens (or creates) the data directory and resumes every stored job.
  explicit MasterCore(MasterOptions options, const scheduler::Clock& clock);

  // Validates, stores and schedules a job. Throws InvalidJob naming the field.
  std::string submit(const v1::JobSpec& spec);

  // A new worker's id: random, so never one given out before, even by an earlier run.
  std::string registerWorker(const v1::RegisterWorkerRequest& request);
  // True when the job's scene, one of its files or a radiosity round input or solution of it
  // is the blob `contentHash`.
  bool jobNeedsBlob(const std::string& jobId, const std::string& contentHash) const;
  // What a worker needs to run the leased task.
  v1::TaskAssignment assignment(const scheduler::LeaseGrant& grant) const;

  // Assembles at most one finished frame; returns false when none was ready.
  bool assembleNextFrame();
  // Merges at most one finished radiosity round; returns false when none was ready.
  bool advanceRadiosity();
  // A radiosity shooter's result (see RadiositySolves::accept).
  void acceptRadiosity(const scheduler::Task& task, const std::string& leaseId,
                       const std::string& bytes);
  // The scheduler's status with the job's radiosity solves. Throws JobNotFound.
  v1::JobStatus status(const std::string& jobId) const;
  void addRadiosityStatus(v1::JobStatus& status) const;

  // Puts a failed or cancelled job back to work (Scheduler::retry).
  v1::JobStatus retry(const std::string& jobId);
  // Renders tiles again (Scheduler::requeue); a done job's files are published again first.
  int requeue(const std::string& jobId, const scheduler::RequeueTarget& target);
  // Removes the spooled tiles of jobs that ended (or are no longer known) and lets go of their
  // scene and asset blobs (a retry publishes them again).
  void releaseEndedJobs();
  // Retention: forgets ended jobs beyond MasterOptions::keepEndedJobs (their files too).
  void forgetOldJobs();

  scheduler::Scheduler& scheduler() { return scheduler_; }
  scheduler::TileIntake& intake() { return intake_; }
  const BlobStore& blobs() const { return blobs_; }
  // Asset files already read and hashed, by identity (a resubmitted scene is not read again).
  const AssetScanCache& assetScans() const { return scanCache_; }
  // Bytes of uploads held in memory, across all workers (FarmLimits::maxInFlightUploadBytes).
  ByteBudget& uploadBudget() { return uploadBudget_; }
  WorkerRegistry& workers() { return workers_; }
  JobOutputs& outputs() { return outputs_; }
  // Files clients uploaded, by content hash (data directory, assets/).
  AssetStore& assetStore() { return assetStore_; }
  // Accepted tiles of frames not assembled yet (the web monitor's live previews read them).
  const scheduler::TileSpool& spool() const { return spool_; }
  // Bytes moved and assembly times, for /metrics.
  FarmMetrics& metrics() { return metrics_; }
  int64_t nowMs() const { return clock_.nowMs(); }
  const MasterOptions& options() const { return options_; }

 private:
  struct JobFiles {
    std::string sceneHash;
    std::vector<SceneAsset> assets;
  };
  JobFiles publishJobFiles(const scheduler::JobRecord& job);
  // Where the job's scene files are: its uploaded files laid out, or its asset_root.
  std::filesystem::path assetRootOf(const scheduler::JobRecord& job) const;
  void dropJobFiles(const std::string& jobId);
  void publishJobFilesIfReleased(const scheduler::JobRecord& job);
  std::vector<AssetHash> assetHashesOf(const std::string& jobId) const;
  void writeRadiositySnapshot(const scheduler::JobRecord& job, int frame,
                              const std::string& solutionBytes, int64_t shots);

  MasterOptions options_;
  const scheduler::Clock& clock_;
  scheduler::SqliteJobStore store_;
  scheduler::Scheduler scheduler_;
  scheduler::TileSpool spool_;
  scheduler::TileIntake intake_;
  scheduler::FrameAssembler assembler_;
  BlobStore blobs_;
  AssetScanCache scanCache_;
  ByteBudget uploadBudget_;
  WorkerRegistry workers_;
  JobOutputs outputs_;
  AssetStore assetStore_;
  RadiositySolves radiosity_;
  FarmMetrics metrics_;
  mutable std::mutex mutex_;
  std::mutex endedJobsMutex_;  // a retry and the tidy of ended jobs, one at a time
  std::map<std::string, JobFiles> jobFiles_;
};

}  // namespace tessera::node
