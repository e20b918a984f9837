#pragma once
// A discrete-event simulation of a render farm around the real scheduler: the Scheduler, its
// ManualClock and its store are the production code; only the network (latency) and the
// rendering (a time per tile, scaled by each worker's speed) are simulated. The scheduler is
// driven the way the master drives it: LeaseTask long polls, heartbeats, uploads, FailTask, the
// 100 ms housekeeping tick (lease expiry, store flush) and serial frame assembly.
//
// Used by tests/bench/farm_sim.cpp (the 1,000-worker run) and tests/scheduler/farm_sim_test.cpp
// (a short run whose invariants are asserted in CI).
#include <fmt/format.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"

namespace tessera::farmsim {

using scheduler::JobStore;
using scheduler::TaskId;

struct SimJob {
  std::string name;
  int64_t arriveMs = 0;
  int frames = 1;
  int width = 1920, height = 1080, tileSize = 64;
  uint32_t priority = 1;
  double msPerPixel = 2.4;  // render time of a pixel on a speed-1 worker (64x64 tile: ~10 s)
};

struct SimConfig {
  int workers = 1000;
  double speedSigma = 0.7;           // log-normal speeds: 5th to 95th percentile span ~10x
  double tileCostSigma = 0.4;        // per-tile variation of the render time (scene content)
  double failingFraction = 0.005;    // workers whose tasks often fail mid-way (FailTask)
  double failProbability = 0.3;      // ...per task
  double vanishingFraction = 0.005;  // workers that stop mid-task and never come back
  int64_t latencyMs = 20;            // one-way network latency (mean, exponential jitter)
  int64_t uploadMs = 100;            // transfer of a tile's EXR
  int64_t heartbeatMs = 2000;
  int64_t assemblyMs = 300;  // master-side assembly of one frame (serial)
  int64_t sampleEveryMs = 5000;
  int64_t settleMs = 60000;  // fairness is judged this long after the last arrival or ending
  scheduler::SchedulerOptions scheduling;
  bool sqlite = true;
  std::filesystem::path databasePath;  // SQLite on disk when set, else ":memory:"
  uint64_t seed = 1;
  std::vector<SimJob> jobs;
  int64_t maxSimulatedMs = 24LL * 3600 * 1000;  // a run that stalls ends here and fails
};

// Counts the rows and commits that reach the store.
class CountingStore final : public JobStore {
 public:
  explicit CountingStore(JobStore& inner) : inner_(inner) {}
  void beginBatch() override { inner_.beginBatch(); }
  void commitBatch() override {
    inner_.commitBatch();
    ++batches;
  }
  void sync() override {
    inner_.sync();
    ++syncs;
  }
  void insertJob(const scheduler::JobRecord& job,
                 const std::vector<scheduler::Task>& tasks) override {
    rows += 1 + tasks.size();
    inner_.insertJob(job, tasks);
  }
  void updateJobState(const std::string& id, v1::JobState state,
                      const std::string& error) override {
    ++rows;
    inner_.updateJobState(id, state, error);
  }
  void updateJobPriority(const std::string& id, uint32_t priority) override {
    ++rows;
    inner_.updateJobPriority(id, priority);
  }
  void updateTask(const scheduler::Task& task) override {
    ++rows;
    inner_.updateTask(task);
  }
  void insertTasks(const std::vector<scheduler::Task>& tasks) override {
    rows += tasks.size();
    inner_.insertTasks(tasks);
  }
  void insertLease(const scheduler::Lease& lease) override {
    ++rows;
    inner_.insertLease(lease);
  }
  void deleteLease(const std::string& id) override {
    ++rows;
    inner_.deleteLease(id);
  }
  void deleteJob(const std::string& id, TaskId first, TaskId last) override {
    ++rows;
    inner_.deleteJob(id, first, last);
  }
  scheduler::StoredState load() override { return inner_.load(); }

  uint64_t rows = 0, batches = 0, syncs = 0;

 private:
  JobStore& inner_;
};

struct UtilisationSample {
  double seconds;
  double busyFraction;  // rendering workers / workers alive
  std::vector<int> runningByJob;
};

struct JobResult {
  std::string id, name;
  uint32_t priority = 1;
  int64_t arriveMs = 0, endMs = -1;
  uint64_t tiles = 0;
  double fairShareRatio = 0;  // mean over contended samples of share / fair share
  double minRatio = 0, maxRatio = 0;
  int contendedSamples = 0;
};

struct SimResult {
  bool finished = false;
  double makespanS = 0, idealS = 0, workOverSpeedS = 0, criticalPathS = 0;
  double farmBusyS = 0;        // worker-seconds spent rendering (including lost work)
  double lostWorkS = 0;        // worker-seconds whose result was refused or never arrived
  double supersededWorkS = 0;  // ...of which a backup copy's result was accepted first
  double schedulerCpuS = 0;    // thread CPU inside scheduler calls
  uint64_t schedulerCalls = 0, tileTasks = 0, acceptedTiles = 0, duplicateAccepts = 0;
  uint64_t leaseExpiries = 0, failedTasks = 0, refusedHealthyUploads = 0, refusedUploads = 0;
  uint64_t supersededTasks = 0;  // copies stopped or refused because another copy was accepted
  uint64_t storeRows = 0, storeBatches = 0;
  double peakRssMb = 0;
  double wallS = 0;
  std::vector<JobResult> jobs;
  std::vector<UtilisationSample> utilisation;
  // Task ids accepted (each exactly once in a correct run), and whether each job ended DONE.
  std::unordered_map<TaskId, int> acceptedCount;
  bool allJobsDone = false;
  std::vector<TaskId> tilesNotDone;  // tile tasks of the scheduler not Done at the end
};

class FarmSimulation {
 public:
  explicit FarmSimulation(SimConfig config) : config_(std::move(config)), random_(config_.seed) {}

  SimResult run() {
    const auto wallStart = std::chrono::steady_clock::now();
    std::unique_ptr<scheduler::SqliteJobStore> sqlite;
    std::unique_ptr<CountingStore> counting;
    if (config_.sqlite) {
      sqlite = std::make_unique<scheduler::SqliteJobStore>(
          config_.databasePath.empty() ? std::filesystem::path(":memory:") : config_.databasePath);
      counting = std::make_unique<CountingStore>(*sqlite);
    }
    scheduler_ = std::make_unique<scheduler::Scheduler>(clock_, counting.get(), config_.scheduling);
    startMs_ = clock_.nowMs();
    makeWorkers();
    for (size_t j = 0; j < config_.jobs.size(); ++j)
      push(config_.jobs[j].arriveMs, EventKind::JobArrives, static_cast<int>(j), 0);
    push(0, EventKind::Housekeeping, -1, 0);
    push(0, EventKind::WakeWaiters, -1, 0);
    push(0, EventKind::Sample, -1, 0);

    while (!events_.empty() && !allDone()) {
      Event event = events_.top();
      events_.pop();
      if (event.atMs > config_.maxSimulatedMs) break;
      const int64_t now = startMs_ + event.atMs;
      if (now > clock_.nowMs()) clock_.advanceMs(now - clock_.nowMs());
      handle(event);
    }
    result_.finished = allDone();
    finish(counting.get());
    result_.wallS =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    return std::move(result_);
  }

 private:
  enum class EventKind {
    JobArrives,
    PollArrives,  // a worker's LeaseTask reaches the master
    TaskArrives,  // the lease reaches the worker; rendering starts
    HeartbeatArrives,
    UploadArrives,  // the finished tile reaches the master
    FailArrives,    // the worker's FailTask reaches the master
    Vanish,         // the worker dies mid-task
    Housekeeping,
    WakeWaiters,
    AssemblyDone,
    Sample,
  };
  struct Event {
    int64_t atMs;
    uint64_t seq;
    EventKind kind;
    int subject;     // worker or job index
    uint64_t epoch;  // the worker's task epoch when scheduled; stale events are ignored
    bool operator>(const Event& other) const {
      return atMs != other.atMs ? atMs > other.atMs : seq > other.seq;
    }
  };
  enum class WorkerKind { Healthy, Failing, Vanishing };
  struct Worker {
    std::string id;
    double speed = 1;
    WorkerKind kind = WorkerKind::Healthy;
    bool gone = false, rendering = false;
    uint64_t epoch = 0;
    std::string leaseId;
    TaskId taskId = 0;
    int job = -1;
    int64_t renderStartMs = 0, renderEndMs = 0;
    int tasksDone = 0, vanishAtTask = -1;
  };

  void push(int64_t atMs, EventKind kind, int subject, uint64_t epoch) {
    events_.push(Event{atMs, nextSeq_++, kind, subject, epoch});
  }
  int64_t simNow() const { return clock_.nowMs() - startMs_; }
  int64_t latency() {
    std::exponential_distribution<double> jitter(1.0);
    return config_.latencyMs / 2 +
           static_cast<int64_t>(jitter(random_) * static_cast<double>(config_.latencyMs) / 2);
  }

  template <typename F>
  auto timed(F&& call) {
    timespec before{}, after{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &before);
    struct Stop {
      timespec& before;
      timespec& after;
      SimResult& result;
      ~Stop() {
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &after);
        result.schedulerCpuS += static_cast<double>(after.tv_sec - before.tv_sec) +
                                static_cast<double>(after.tv_nsec - before.tv_nsec) * 1e-9;
        result.schedulerCalls++;
      }
    } stop{before, after, result_};
    return call();
  }

  void makeWorkers() {
    std::lognormal_distribution<double> speed(0.0, config_.speedSigma);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    workers_.resize(config_.workers);
    for (int i = 0; i < config_.workers; ++i) {
      Worker& worker = workers_[i];
      worker.id = fmt::format("w{}", i);
      worker.speed = speed(random_);
      const double draw = unit(random_);
      if (draw < config_.failingFraction) {
        worker.kind = WorkerKind::Failing;
      } else if (draw < config_.failingFraction + config_.vanishingFraction) {
        worker.kind = WorkerKind::Vanishing;
        worker.vanishAtTask = static_cast<int>(unit(random_) * 40);
      }
      totalSpeed_ += worker.speed;
      maxSpeed_ = std::max(maxSpeed_, worker.speed);
      // Workers register over the first two seconds.
      push(static_cast<int64_t>(unit(random_) * 2000), EventKind::PollArrives, i, 0);
    }
  }

  // Render time of a tile on a speed-1 worker: a pure function of the tile, so that runs with
  // different stores or options render the same work.
  double tileCostMs(const scheduler::Task& task) const {
    const SimJob& job = config_.jobs[jobIndex_.at(task.jobId)];
    std::mt19937_64 tileRandom(task.id * 0x9E3779B97F4A7C15ull ^ config_.seed);
    std::lognormal_distribution<double> variation(
        -0.5 * config_.tileCostSigma * config_.tileCostSigma, config_.tileCostSigma);
    return job.msPerPixel * task.width() * task.height() * variation(tileRandom);
  }

  bool allDone() const {
    return submitted_ == config_.jobs.size() && jobsEnded_ == config_.jobs.size();
  }

  void handle(const Event& event) {
    switch (event.kind) {
      case EventKind::JobArrives:
        return submitJob(event.subject);
      case EventKind::PollArrives:
        return poll(event.subject);
      case EventKind::TaskArrives:
        return startTask(event);
      case EventKind::HeartbeatArrives:
        return heartbeat(event);
      case EventKind::UploadArrives:
        return upload(event);
      case EventKind::FailArrives:
        return failTask(event);
      case EventKind::Vanish:
        return vanish(event);
      case EventKind::Housekeeping:
        return housekeeping();
      case EventKind::WakeWaiters:
        return wakeWaiters();
      case EventKind::AssemblyDone:
        return assemblyDone();
      case EventKind::Sample:
        return sample();
    }
  }

  void submitJob(int index) {
    const SimJob& simJob = config_.jobs[index];
    scheduler::JobRecord record;
    record.spec.set_name(simJob.name);
    record.spec.set_output_pattern(simJob.name + ".####.exr");
    record.frameStart = 1;
    record.frameEnd = simJob.frames;
    record.width = simJob.width;
    record.height = simJob.height;
    record.tileSize = simJob.tileSize;
    record.priority = simJob.priority;
    record.channels = {"R", "G", "B", "A"};
    const std::string id = timed([&] { return scheduler_->submit(record); });
    jobIndex_[id] = index;
    jobIds_.push_back(id);
    JobResult job;
    job.id = id;
    job.name = simJob.name;
    job.priority = simJob.priority;
    job.arriveMs = simJob.arriveMs;
    // Every tile task of the job: its cost enters the ideal makespan.
    double maxTileMs = 0;
    const auto status = scheduler_->status(id);
    job.tiles = status.tiles_total();
    result_.tileTasks += job.tiles;
    for (int frame = 1; frame <= simJob.frames; ++frame)
      for (const auto& tile : scheduler_->tilesOfFrame(id, frame)) {
        const double cost = tileCostMs(tile);
        totalWorkMs_ += cost;
        maxTileMs = std::max(maxTileMs, cost);
      }
    criticalPathMs_ =
        std::max(criticalPathMs_, static_cast<double>(simJob.arriveMs) + maxTileMs / maxSpeed_ +
                                      static_cast<double>(config_.assemblyMs));
    result_.jobs.push_back(job);
    ++submitted_;
    lastChangeMs_ = simNow();
    wakeWaiters(false);
  }

  void poll(int w) {
    Worker& worker = workers_[w];
    if (worker.gone) return;
    auto grant = timed([&] { return scheduler_->lease(worker.id); });
    if (!grant) {
      waiters_.push_back(w);  // a long poll: answered when work appears
      return;
    }
    assign(w, *grant);
  }

  void assign(int w, const scheduler::LeaseGrant& grant) {
    Worker& worker = workers_[w];
    worker.leaseId = grant.lease.id;
    worker.taskId = grant.task.id;
    worker.job = jobIndex_.at(grant.task.jobId);
    ++worker.epoch;
    push(simNow() + latency(), EventKind::TaskArrives, w, worker.epoch);
  }

  void wakeWaiters(bool reschedule = true) {
    while (!waiters_.empty()) {
      const int w = waiters_.front();
      auto grant = timed([&] { return scheduler_->lease(workers_[w].id); });
      if (!grant) break;
      waiters_.pop_front();
      assign(w, *grant);
    }
    // The master re-checks waiting polls every 50 ms (retry backoffs end without an event).
    if (reschedule) push(simNow() + 50, EventKind::WakeWaiters, -1, 0);
  }

  void startTask(const Event& event) {
    Worker& worker = workers_[event.subject];
    if (worker.gone || event.epoch != worker.epoch) return;
    const auto task = scheduler_->task(worker.taskId);
    const double duration = tileCostMs(task) / worker.speed;
    worker.rendering = true;
    worker.renderStartMs = simNow();
    worker.renderEndMs = simNow() + static_cast<int64_t>(duration);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int64_t partway = simNow() + static_cast<int64_t>(duration * unit(random_));
    if (worker.kind == WorkerKind::Vanishing && worker.tasksDone == worker.vanishAtTask) {
      push(partway, EventKind::Vanish, event.subject, worker.epoch);
    } else if (worker.kind == WorkerKind::Failing && unit(random_) < config_.failProbability) {
      push(partway + latency(), EventKind::FailArrives, event.subject, worker.epoch);
    } else {
      push(worker.renderEndMs + config_.uploadMs + latency(), EventKind::UploadArrives,
           event.subject, worker.epoch);
    }
    for (int64_t beat = worker.renderStartMs + config_.heartbeatMs; beat < worker.renderEndMs;
         beat += config_.heartbeatMs)
      push(beat + latency(), EventKind::HeartbeatArrives, event.subject, worker.epoch);
  }

  // The worker stops rendering; the time spent so far is lost unless the result was accepted.
  void stopRendering(Worker& worker, bool lost) {
    if (!worker.rendering) return;
    const int64_t end = std::min(simNow(), worker.renderEndMs);
    const double busy = static_cast<double>(end - worker.renderStartMs) / 1000.0;
    result_.farmBusyS += busy;
    if (lost) result_.lostWorkS += busy;
    if (lost && superseded(worker)) {
      result_.supersededWorkS += busy;
      ++result_.supersededTasks;
    }
    worker.rendering = false;
    ++worker.epoch;
  }

  bool superseded(const Worker& worker) const {
    return worker.taskId != 0 &&
           scheduler_->task(worker.taskId).state == scheduler::TaskState::Done;
  }

  void heartbeat(const Event& event) {
    Worker& worker = workers_[event.subject];
    if (worker.gone || event.epoch != worker.epoch) return;
    const auto result = timed([&] { return scheduler_->heartbeat(worker.id, {worker.leaseId}); });
    if (!result.stopLeaseIds.empty()) {
      stopRendering(worker, true);
      push(simNow() + 2 * latency(), EventKind::PollArrives, event.subject, 0);
    }
  }

  void upload(const Event& event) {
    Worker& worker = workers_[event.subject];
    if (worker.gone || event.epoch != worker.epoch) return;
    bool accepted = true;
    try {
      timed([&] { scheduler_->complete(worker.leaseId); });
    } catch (const scheduler::LeaseRefused&) {
      accepted = false;
    }
    if (accepted) {
      ++result_.acceptedTiles;
      if (++result_.acceptedCount[worker.taskId] > 1) ++result_.duplicateAccepts;
    } else {
      ++result_.refusedUploads;
      if (worker.kind == WorkerKind::Healthy && !superseded(worker))
        ++result_.refusedHealthyUploads;
    }
    stopRendering(worker, !accepted);
    ++worker.tasksDone;
    push(simNow() + 2 * latency(), EventKind::PollArrives, event.subject, 0);
  }

  void failTask(const Event& event) {
    Worker& worker = workers_[event.subject];
    if (worker.gone || event.epoch != worker.epoch) return;
    try {
      timed([&] { scheduler_->fail(worker.leaseId, "simulated render failure"); });
    } catch (const scheduler::LeaseRefused&) {
    }
    ++result_.failedTasks;
    stopRendering(worker, true);
    ++worker.tasksDone;
    push(simNow() + 2 * latency(), EventKind::PollArrives, event.subject, 0);
  }

  void vanish(const Event& event) {
    Worker& worker = workers_[event.subject];
    if (worker.gone || event.epoch != worker.epoch) return;
    stopRendering(worker, true);
    worker.gone = true;
    totalSpeedLostMs_ += worker.speed * static_cast<double>(simNow());
  }

  void housekeeping() {
    timed([&] { scheduler_->expireLeases(); });
    result_.leaseExpiries = expiredSoFar();
    startAssembly();
    push(simNow() + 100, EventKind::Housekeeping, -1, 0);
  }

  // Lease expiries counted by the attempts the scheduler charged to tasks of vanished workers.
  size_t expiredSoFar() {
    size_t expired = 0;
    for (auto& worker : workers_)
      if (worker.gone && worker.taskId != 0 && !worker.leaseId.empty()) {
        try {
          scheduler_->checkLease(worker.leaseId);
        } catch (const scheduler::LeaseRefused&) {
          ++expired;
          worker.leaseId.clear();
        }
      }
    return expiredCount_ += expired;
  }

  void startAssembly() {
    if (assembling_) return;
    auto task = timed([&] { return scheduler_->takeAssembly(); });
    if (!task) return;
    // The master reads the frame's tiles in their fixed order to assemble them.
    const auto tiles = timed([&] { return scheduler_->tilesOfFrame(task->jobId, task->frame); });
    assembling_ = task->id;
    assemblyJob_ = task->jobId;
    push(simNow() + config_.assemblyMs, EventKind::AssemblyDone, -1, 0);
  }

  void assemblyDone() {
    timed([&] { scheduler_->finishAssembly(*assembling_, "frame.exr"); });
    assembling_.reset();
    const auto state = scheduler_->status(assemblyJob_).state();
    if (state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED) {
      for (auto& job : result_.jobs)
        if (job.id == assemblyJob_ && job.endMs < 0) {
          job.endMs = simNow();
          ++jobsEnded_;
          lastChangeMs_ = simNow();
        }
    }
    startAssembly();
  }

  void sample() {
    int alive = 0, busy = 0;
    UtilisationSample point;
    point.seconds = static_cast<double>(simNow()) / 1000.0;
    point.runningByJob.assign(config_.jobs.size(), 0);
    for (const auto& worker : workers_) {
      if (worker.gone) continue;
      ++alive;
      if (worker.rendering) {
        ++busy;
        point.runningByJob[worker.job]++;
      }
    }
    point.busyFraction = alive ? static_cast<double>(busy) / alive : 0.0;
    result_.utilisation.push_back(point);
    judgeFairness(point);
    push(simNow() + config_.sampleEveryMs, EventKind::Sample, -1, 0);
  }

  // Each job with a backlog should hold workers in proportion to its priority among the jobs
  // with a backlog (the scheduler's fair share).
  void judgeFairness(const UtilisationSample& point) {
    if (simNow() - lastChangeMs_ < config_.settleMs) return;
    std::vector<size_t> contending;
    uint64_t prioritySum = 0, runningSum = 0;
    for (size_t j = 0; j < result_.jobs.size(); ++j) {
      const auto status = scheduler_->status(result_.jobs[j].id);
      if (status.tiles_total() - status.tiles_done() <= status.tasks_running()) continue;
      contending.push_back(j);
      prioritySum += result_.jobs[j].priority;
      runningSum += point.runningByJob[jobIndex_.at(result_.jobs[j].id)];
    }
    if (contending.size() < 2 || runningSum == 0) return;
    for (size_t j : contending) {
      JobResult& job = result_.jobs[j];
      const double share =
          static_cast<double>(point.runningByJob[jobIndex_.at(job.id)]) / runningSum;
      const double fair = static_cast<double>(job.priority) / prioritySum;
      const double ratio = share / fair;
      job.fairShareRatio += ratio;
      job.minRatio = job.contendedSamples ? std::min(job.minRatio, ratio) : ratio;
      job.maxRatio = job.contendedSamples ? std::max(job.maxRatio, ratio) : ratio;
      job.contendedSamples++;
    }
  }

  void finish(CountingStore* counting) {
    int64_t end = 0;
    for (auto& job : result_.jobs) {
      end = std::max(end, job.endMs);
      if (job.contendedSamples) job.fairShareRatio /= job.contendedSamples;
    }
    for (auto& worker : workers_) stopRendering(worker, true);
    result_.makespanS = static_cast<double>(end) / 1000.0;
    // Vanished workers count with the time they were there.
    const double speedTimeMs =
        (totalSpeed_ - totalSpeedGoneAtEnd()) * static_cast<double>(end) + totalSpeedLostMs_;
    const double effectiveSpeed = end > 0 ? speedTimeMs / static_cast<double>(end) : totalSpeed_;
    const int64_t firstArrival = config_.jobs.empty()
                                     ? 0
                                     : std::min_element(config_.jobs.begin(), config_.jobs.end(),
                                                        [](const SimJob& a, const SimJob& b) {
                                                          return a.arriveMs < b.arriveMs;
                                                        })
                                           ->arriveMs;
    result_.workOverSpeedS =
        (totalWorkMs_ / effectiveSpeed + static_cast<double>(firstArrival)) / 1000.0;
    result_.criticalPathS = criticalPathMs_ / 1000.0;
    int totalFrames = 0;
    for (const auto& job : config_.jobs) totalFrames += job.frames;
    const double assemblyS =
        static_cast<double>(totalFrames) * static_cast<double>(config_.assemblyMs) / 1000.0;
    result_.idealS = std::max({result_.workOverSpeedS, result_.criticalPathS, assemblyS});
    if (counting) {
      result_.storeRows = counting->rows;
      result_.storeBatches = counting->batches;
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    result_.peakRssMb = static_cast<double>(usage.ru_maxrss) / 1024.0;
    bool allDone = true;
    for (const auto& job : result_.jobs) {
      if (scheduler_->status(job.id).state() != v1::JOB_DONE) allDone = false;
      const SimJob& simJob = config_.jobs[jobIndex_.at(job.id)];
      for (int frame = 1; frame <= simJob.frames; ++frame)
        for (const auto& tile : scheduler_->tilesOfFrame(job.id, frame))
          if (tile.state != scheduler::TaskState::Done) result_.tilesNotDone.push_back(tile.id);
    }
    result_.allJobsDone = allDone && result_.jobs.size() == config_.jobs.size();
  }

  double totalSpeedGoneAtEnd() const {
    double gone = 0;
    for (const auto& worker : workers_)
      if (worker.gone) gone += worker.speed;
    return gone;
  }

  SimConfig config_;
  std::mt19937_64 random_;
  scheduler::ManualClock clock_;
  std::unique_ptr<scheduler::Scheduler> scheduler_;
  int64_t startMs_ = 0;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  uint64_t nextSeq_ = 0;
  std::vector<Worker> workers_;
  std::deque<int> waiters_;
  std::unordered_map<std::string, int> jobIndex_;
  std::vector<std::string> jobIds_;
  size_t submitted_ = 0, jobsEnded_ = 0;
  std::optional<TaskId> assembling_;
  std::string assemblyJob_;
  double totalSpeed_ = 0, maxSpeed_ = 0, totalWorkMs_ = 0, criticalPathMs_ = 0;
  double totalSpeedLostMs_ = 0;
  size_t expiredCount_ = 0;
  int64_t lastChangeMs_ = 0;
  SimResult result_;
};

}  // namespace tessera::farmsim
