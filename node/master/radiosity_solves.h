#pragma once
// The master's side of radiosity solves run as farm tasks. For every solve of a job it keeps the
// patch mesh (prepared by a worker's setup task, or found in the store under the solve's farm
// key: the master builds no frame) and the merged progress; it writes each round's input (the
// shooters and their unshot radiosity) as a content-addressed blob, adds the round's shooter tasks,
// takes their partial results, merges a round once all its parts are in (fixed-point sums: any
// split and arrival order give the same bits), decides from the merged state whether to stop (the
// solve's own rule, ProgressiveRounds), and finally publishes the solution blob and completes the
// solve's gate so the frames' tiles render with it.
//
// Durable: progress before each round, round inputs, partials and solutions are files named by
// content (or by round and slice) under the data directory, indexed in radiosity.db (SQLite).
// A restarted master reopens each solve at its last recorded round.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "node/common/blob_store.h"
#include "node/common/radiosity_problem.h"
#include "scheduler/radiosity_round_store.h"
#include "scheduler/scheduler.h"
#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// A shooter result that does not fit its task (refused; the task is retried).
struct RadiosityResultRejected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RadiositySolves {
 public:
  // `indexInMemory`: radiosity.db is not kept on disk (a throwaway master).
  RadiositySolves(scheduler::Scheduler& scheduler, BlobStore& blobs,
                  const std::filesystem::path& dataDirectory, bool indexInMemory = false);
  ~RadiositySolves();

  // Opens the solves of a stored job (its gates are in the graph), whose assets have these
  // hashes: with a stored preparation, starts round 0 or resumes at the last recorded round;
  // otherwise adds the solve's setup task. Throws for stored state that no longer fits.
  void open(const scheduler::JobRecord& job, const std::vector<AssetHash>& assets);

  // A shooter task's result under `leaseId`: checked against the round, stored, then completed.
  // Throws RadiosityResultRejected, or LeaseRefused from the scheduler.
  void accept(const scheduler::Task& task, const std::string& leaseId, const std::string& bytes);

  // Starts one solve whose setup result came in, or merges at most one round whose parts are all
  // done (and starts the next, or ends the solve). Returns false when there was nothing to do.
  bool advance();

  // Lets go of an ended job's solves (memory and blob references); open() picks them up again
  // for a retried job from the radiosity store.
  void close(const std::string& jobId);
  // close(), and deletes the job's rounds from the radiosity store (a job forgotten for good).
  void forget(const std::string& jobId);

  // The radiosity fields of a leased task's assignment.
  void fillAssignment(const scheduler::Task& task, v1::TaskAssignment& assignment) const;
  void addStatus(v1::JobStatus& status) const;
  // True when `hash` is the current round input or the solution of one of the job's solves
  // (GetAsset serves it to a worker holding a lease of the job).
  bool jobNeedsBlob(const std::string& jobId, const std::string& hash) const;

  // Called after every merged round of a job that asked for snapshots, with the partial
  // solution's bytes, the solve's first frame and the number of shots so far.
  using SnapshotWriter = std::function<void(const scheduler::JobRecord& job, int frame,
                                            const std::string& solutionBytes, int64_t shots)>;
  void setSnapshotWriter(SnapshotWriter writer) { snapshots_ = std::move(writer); }

 private:
  struct Solve;
  Solve* find(const std::string& jobId, int solve) const;
  std::string writeBlob(const std::string& bytes);
  std::string readBlob(const std::string& hash) const;
  void publish(Solve& solve, const std::string& hash);
  std::filesystem::path partialPath(const Solve& solve, int64_t round, int part, int parts) const;
  void acceptSetup(const scheduler::Task& task, const std::string& leaseId,
                   const std::string& bytes);
  void begin(Solve& solve);
  void startRound(Solve& solve);
  void finish(Solve& solve);
  bool mergeIfComplete(Solve& solve);

  scheduler::Scheduler& scheduler_;
  BlobStore& blobs_;
  std::filesystem::path directory_;
  scheduler::RadiosityRoundStore store_;
  SnapshotWriter snapshots_;
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::unique_ptr<Solve>> solves_;
};

}  // namespace tessera::node
