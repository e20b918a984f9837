#include "node/master/radiosity_solves.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "node/common/content_hash.h"
#include "node/common/radiosity_problem.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity/progress_serialization.h"
#include "renderer/radiosity/progressive_solver.h"
#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/round_partial.h"
#include "renderer/radiosity/solution_key.h"
#include "renderer/radiosity/solution_serialization.h"
#include "scheduler/radiosity_task.h"

namespace tessera::node {

namespace fs = std::filesystem;

struct RadiositySolves::Solve {
  scheduler::JobRecord job;
  int index = 0;
  std::vector<int> frames;
  scheduler::TaskId gate = 0;
  std::string farmKey;
  bool prepared = false;  // `problem` is known (from the store or a setup task)
  bool begun = false;     // and the solve started, resumed or ended from it
  radiosity::PreparedSolve problem;
  // The rounds the preparing worker shot itself, until the solve begins from them (in memory
  // only: a restarted master starts from round 0 again, with the same bits).
  std::optional<radiosity::ProgressiveProgress> headStart;
  std::unique_ptr<radiosity::ProgressiveRounds> rounds;
  int64_t round = 0;
  radiosity::RoundInput input;
  std::string inputHash;
  std::vector<scheduler::TaskId> parts;
  std::string solutionHash;
  std::string published;  // the blob this solve holds a BlobStore reference to
  bool done = false;
  std::vector<double> history;  // unshot fraction after each round merged by this master
  // Measured by this master since it opened the solve (logged when the solve ends).
  std::chrono::steady_clock::time_point opened = std::chrono::steady_clock::now();
  uint64_t preparedBytes = 0;  // the setup task's result
  uint64_t inputBytes = 0;     // round inputs, once per shooter task (an upper bound on fetches)
  uint64_t partialBytes = 0;   // accepted shooter results
  double mergeSeconds = 0;     // merging rounds and starting the next (on the master)

  size_t patches() const { return problem.mesh.patches.size(); }
};

namespace {

std::vector<uint8_t> toVector(const std::string& bytes) {
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

std::string toString(const std::vector<uint8_t>& bytes) {
  return std::string(bytes.begin(), bytes.end());
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("radiosity: cannot read " + path.string());
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Written to a temporary name and renamed, so a crash never leaves half a file.
void writeFileAtomically(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  const fs::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw std::runtime_error("radiosity: cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

// Rounds still to go from the decay of the unshot fraction over the last few rounds.
double roundsLeft(const std::vector<double>& history, double threshold) {
  if (history.size() < 2) return -1.0;
  const size_t m = std::min<size_t>(8, history.size() - 1);
  const double now = history.back(), before = history[history.size() - 1 - m];
  if (now <= threshold) return 0.0;
  if (!(now > 0.0 && before > now)) return -1.0;
  const double rate = std::pow(now / before, 1.0 / static_cast<double>(m));
  return std::ceil(std::log(threshold / now) / std::log(rate));
}

// How long the worker preparing a solve may shoot its first rounds itself (JobSpec).
uint32_t headStartMs(const v1::JobSpec& spec, int activeWorkers) {
  constexpr uint32_t kLongest = 600000;  // a bound on what a lease may hold back unreported
  if (!spec.radiosity_snapshots().empty()) return 0;  // a snapshot after every farm round
  if (spec.has_radiosity_head_start_ms()) return std::min(spec.radiosity_head_start_ms(), kLongest);
  if (spec.radiosity_round_tasks() > 0) return 0;  // every round split as asked
  // One worker gains nothing from sharing rounds out; with more, a short head start still ends
  // a small solve on one worker, and a big one loses little.
  return activeWorkers <= 1 ? 10000 : 300;
}

// A head start must be progress of this solve from its initial state: counts in range (round
// numbers below 0 name a solve's gate and setup tasks) and the emitted and unshot power that
// its own state gives. Throws RadiosityError.
void checkHeadStart(const radiosity::ProgressiveProgress& p,
                    const radiosity::PreparedSolve& prepared) {
  if (p.rounds < 0 || p.rounds > p.shots || p.shots > prepared.settings.maxShots ||
      p.rounds >= std::numeric_limits<int>::max())
    throw radiosity::RadiosityError(fmt::format(
        "radiosity setup result: a head start of {} rounds and {} shots (at most {} shots)",
        p.rounds, p.shots, prepared.settings.maxShots));
  const double emitted = radiosity::unshotPower(
      prepared.mesh, radiosity::RadiosityState::initial(prepared.mesh, prepared.pointIrradiance));
  const double unshot = radiosity::unshotPower(prepared.mesh, p.state);
  if (p.emitted != emitted || p.unshot != unshot)
    throw radiosity::RadiosityError(fmt::format(
        "radiosity setup result: a head start with emitted power {} and unshot power {}, where "
        "the solve starts from {} and its state holds {}",
        p.emitted, p.unshot, emitted, unshot));
}

}  // namespace

RadiositySolves::RadiositySolves(scheduler::Scheduler& scheduler, BlobStore& blobs,
                                 const fs::path& dataDirectory, bool indexInMemory)
    : scheduler_(scheduler),
      blobs_(blobs),
      directory_(dataDirectory / "radiosity"),
      store_((fs::create_directories(dataDirectory),
              indexInMemory ? fs::path(":memory:") : dataDirectory / "radiosity.db")) {
  fs::create_directories(directory_ / "blobs");
}

RadiositySolves::~RadiositySolves() = default;

std::string RadiositySolves::writeBlob(const std::string& bytes) {
  const std::string hash = contentHash(bytes);
  const fs::path path = directory_ / "blobs" / hash;
  if (!fs::exists(path)) writeFileAtomically(path, bytes);
  return hash;
}

std::string RadiositySolves::readBlob(const std::string& hash) const {
  std::string bytes = readFile(directory_ / "blobs" / hash);
  if (contentHash(bytes) != hash)
    throw std::runtime_error("radiosity: blob " + hash + " does not match its hash");
  return bytes;
}

// A solve offers workers one blob at a time: its current round input, then its solution.
void RadiositySolves::publish(Solve& s, const std::string& hash) {
  blobs_.addFile(hash, directory_ / "blobs", hash);
  if (!s.published.empty()) blobs_.release(s.published);
  s.published = hash;
}

fs::path RadiositySolves::partialPath(const Solve& solve, int64_t round, int part,
                                      int parts) const {
  return directory_ / "partials" / solve.job.id /
         fmt::format("s{}-r{}-p{}-of{}", solve.index, round, part, parts);
}

RadiositySolves::Solve* RadiositySolves::find(const std::string& jobId, int solve) const {
  auto it = solves_.find({jobId, solve});
  return it == solves_.end() ? nullptr : it->second.get();
}

void RadiositySolves::open(const scheduler::JobRecord& job, const std::vector<AssetHash>& assets) {
  const auto radiosityTasks = scheduler_.tasksOfKind(job.id, scheduler::TaskKind::Radiosity);
  const auto tiles = scheduler_.tasksOfKind(job.id, scheduler::TaskKind::Tile);
  std::lock_guard lock(mutex_);
  for (const scheduler::Task& gate : radiosityTasks) {
    const auto info = scheduler::radiosityInfo(gate);
    if (!info.gate() || find(job.id, info.solve)) continue;
    auto solve = std::make_unique<Solve>();
    Solve& s = *solve;
    s.job = job;
    s.index = info.solve;
    s.gate = gate.id;
    for (const scheduler::Task& tile : tiles)
      if (std::find(tile.dependencies.begin(), tile.dependencies.end(), gate.id) !=
              tile.dependencies.end() &&
          (s.frames.empty() || s.frames.back() != tile.frame))
        s.frames.push_back(tile.frame);
    s.farmKey = farmSolveKey(job.spec.scene(), assets, gate.frame);
    solves_[{job.id, s.index}] = std::move(solve);
    if (auto hash = store_.preparation(s.farmKey)) {
      // Prepared before (this job before a restart, or another job with the same scene).
      std::optional<radiosity::PreparedSolve> prepared;
      try {
        prepared = radiosity::deserializePreparedSolve(toVector(readBlob(*hash)));
      } catch (const std::exception& error) {
        spdlog::warn(
            "job {} radiosity solve {}: stored preparation {} unusable ({}); preparing "
            "again",
            job.id, s.index, *hash, error.what());
      }
      if (prepared) {
        s.problem = std::move(*prepared);
        s.prepared = true;
        begin(s);
        continue;
      }
    }
    // A worker prepares it: the graph's setup task (a restarted master's or a retried job's),
    // or a new one.
    const bool hasSetup =
        std::any_of(radiosityTasks.begin(), radiosityTasks.end(), [&](const scheduler::Task& t) {
          const auto i = scheduler::radiosityInfo(t);
          return i.setup() && i.solve == s.index && t.state != scheduler::TaskState::Done;
        });
    if (!hasSetup)
      scheduler_.addTasks(job.id, {scheduler::radiositySetup(job.id, s.index, gate.frame)});
  }
}

void RadiositySolves::begin(Solve& s) {
  s.begun = true;
  if (!s.problem.needed) {
    // No progressive solve for the frames: their workers make what the renderer needs alone.
    s.done = true;
    scheduler_.finishMasterTask(s.gate);
    spdlog::info("job {} radiosity solve {}: the frames need no farm solve", s.job.id, s.index);
    return;
  }
  const size_t n = s.patches();
  if (auto solution = store_.solution(s.job.id, s.index)) {
    readBlob(*solution);
    s.solutionHash = *solution;
    publish(s, s.solutionHash);
    s.done = true;
    if (scheduler_.task(s.gate).state != scheduler::TaskState::Done)
      scheduler_.finishMasterTask(s.gate);
    return;
  }
  const auto last = store_.lastRound(s.job.id, s.index);
  if (!last) {
    if (s.headStart) {
      s.round = s.headStart->rounds;
      s.rounds = std::make_unique<radiosity::ProgressiveRounds>(s.problem.mesh, s.problem.settings,
                                                                std::move(*s.headStart));
      s.headStart.reset();
      spdlog::debug("job {} radiosity solve {}: the preparing worker shot rounds 0 to {}", s.job.id,
                    s.index, s.round - 1);
    } else {
      s.rounds = std::make_unique<radiosity::ProgressiveRounds>(
          s.problem.mesh, s.problem.settings,
          radiosity::RadiosityState::initial(s.problem.mesh, s.problem.pointIrradiance));
    }
    startRound(s);
    return;
  }
  s.round = last->round;
  s.rounds = std::make_unique<radiosity::ProgressiveRounds>(
      s.problem.mesh, s.problem.settings,
      radiosity::deserializeProgress(toVector(readBlob(last->progressHash)), s.problem.key, n));
  if (last->inputHash.empty()) {
    finish(s);
    return;
  }
  s.inputHash = last->inputHash;
  s.input = radiosity::deserializeRoundInput(toVector(readBlob(s.inputHash)),
                                             s.problem.mesh.shooters.size());
  publish(s, s.inputHash);
  for (const scheduler::Task& task :
       scheduler_.tasksOfKind(s.job.id, scheduler::TaskKind::Radiosity)) {
    const auto part = scheduler::radiosityInfo(task);
    if (part.shooter() && part.solve == s.index && part.round == s.round)
      s.parts.push_back(task.id);
  }
  spdlog::info("job {} radiosity solve {}: resuming at round {} ({} shots merged)", s.job.id,
               s.index, s.round, s.rounds->progress().shots);
  if (s.parts.empty()) {
    // The master stopped after recording the round and before adding its tasks.
    const int parts = s.job.spec.radiosity_round_tasks() > 0
                          ? static_cast<int>(s.job.spec.radiosity_round_tasks())
                          : std::max(1, scheduler_.activeWorkers());
    for (const auto& task : scheduler_.addTasks(
             s.job.id, scheduler::radiosityRoundTasks(s.job.id, s.index, s.frames.front(),
                                                      static_cast<int>(s.round),
                                                      s.input.shooters.size(), parts)))
      s.parts.push_back(task.id);
  }
}

void RadiositySolves::startRound(Solve& s) {
  const auto& progress = s.rounds->progress();
  const std::string progressHash =
      writeBlob(toString(radiosity::serializeProgress(s.problem.key, progress)));
  if (s.rounds->done()) {
    store_.putRound(s.job.id, s.index, {s.round, progressHash, ""});
    finish(s);
    return;
  }
  s.input = radiosity::makeRoundInput(s.problem.mesh, s.problem.key, s.round, progress.state,
                                      s.rounds->nextShooters());
  const std::string inputBytes = toString(radiosity::serializeRoundInput(s.input));
  s.inputHash = writeBlob(inputBytes);
  publish(s, s.inputHash);
  store_.putRound(s.job.id, s.index, {s.round, progressHash, s.inputHash});
  const int parts = s.job.spec.radiosity_round_tasks() > 0
                        ? static_cast<int>(s.job.spec.radiosity_round_tasks())
                        : std::max(1, scheduler_.activeWorkers());
  s.parts.clear();
  for (const auto& task : scheduler_.addTasks(
           s.job.id,
           scheduler::radiosityRoundTasks(
               s.job.id, s.index, s.frames.empty() ? s.job.frameStart : s.frames.front(),
               static_cast<int>(s.round), static_cast<uint32_t>(s.input.shooters.size()), parts)))
    s.parts.push_back(task.id);
  s.inputBytes += inputBytes.size() * s.parts.size();
}

void RadiositySolves::finish(Solve& s) {
  const radiosity::SolveReport report = s.rounds->report();
  const radiosity::RadiositySolution solution =
      radiosity::makeSolution(s.problem.mesh, s.rounds->progress().state, report, s.problem.key);
  s.solutionHash = writeBlob(toString(radiosity::serializeSolution(solution)));
  publish(s, s.solutionHash);
  store_.putSolution(s.job.id, s.index, s.solutionHash);
  s.done = true;
  s.parts.clear();
  scheduler_.finishMasterTask(s.gate);
  spdlog::info("job {} radiosity solve {} ({} patches): {}", s.job.id, s.index, s.patches(),
               report.message);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.opened).count();
  const double rounds = static_cast<double>(std::max<int64_t>(1, s.history.size()));
  spdlog::info(
      "job {} radiosity solve {}: {} rounds merged in {:.3f} s of wall time ({:.3f} s of it "
      "merging); moved {} B of preparation once, {} B of round inputs and {} B of shooter "
      "results ({:.0f} B per round, {:.1f} B per patch and round)",
      s.job.id, s.index, s.history.size(), seconds, s.mergeSeconds, s.preparedBytes, s.inputBytes,
      s.partialBytes, static_cast<double>(s.inputBytes + s.partialBytes) / rounds,
      static_cast<double>(s.inputBytes + s.partialBytes) / rounds /
          static_cast<double>(std::max<size_t>(1, s.patches())));
}

void RadiositySolves::acceptSetup(const scheduler::Task& task, const std::string& leaseId,
                                  const std::string& bytes) {
  const auto info = scheduler::radiosityInfo(task);
  {
    std::lock_guard lock(mutex_);
    Solve* s = find(task.jobId, info.solve);
    std::string problem;
    radiosity::PreparedSolve prepared;
    v1::RadiositySetupResult result;
    std::optional<radiosity::ProgressiveProgress> headStart;
    if (!s) {
      problem = fmt::format("radiosity setup result for solve {} of job {}: no such solve",
                            info.solve, task.jobId);
    } else if (!result.ParseFromString(bytes)) {
      problem = fmt::format(
          "radiosity setup result for solve {} of job {}: not a RadiositySetupResult message",
          info.solve, task.jobId);
    } else {
      try {
        prepared = radiosity::deserializePreparedSolve(toVector(result.prepared_solve()));
        if (!result.head_start().empty()) {
          if (!prepared.needed)
            throw radiosity::RadiosityError("radiosity setup result: a head start for no solve");
          headStart = radiosity::deserializeProgress(toVector(result.head_start()), prepared.key,
                                                     prepared.mesh.patches.size());
          checkHeadStart(*headStart, prepared);
        }
      } catch (const radiosity::RadiosityError& error) {
        problem = error.what();
      }
    }
    if (!problem.empty()) {
      scheduler_.fail(leaseId, problem);
      throw RadiosityResultRejected(problem);
    }
    // A second result (a redone setup) has the same bytes: the first one stands.
    if (!s->prepared) {
      store_.putPreparation(s->farmKey, writeBlob(result.prepared_solve()));
      s->problem = std::move(prepared);
      s->prepared = true;
      s->preparedBytes = result.prepared_solve().size();
      s->headStart = std::move(headStart);
    }
  }
  scheduler_.complete(leaseId);
}

void RadiositySolves::accept(const scheduler::Task& task, const std::string& leaseId,
                             const std::string& bytes) {
  const auto info = scheduler::radiosityInfo(task);
  if (info.setup()) {
    acceptSetup(task, leaseId, bytes);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    Solve* s = find(task.jobId, info.solve);
    std::string problem;
    if (!s || s->done || !s->begun || !info.shooter() || info.round != s->round) {
      problem = fmt::format(
          "radiosity result for solve {} round {} of job {}: no such round is "
          "running",
          info.solve, info.round, task.jobId);
    } else {
      try {
        radiosity::deserializeRoundPartial(toVector(bytes), s->input, info.part, info.parts,
                                           s->patches());
      } catch (const radiosity::RadiosityError& error) {
        problem = error.what();
      }
    }
    if (!problem.empty()) {
      // Like a bad tile: nothing is stored and the task is retried as a failed attempt.
      scheduler_.fail(leaseId, problem);
      throw RadiosityResultRejected(problem);
    }
    // The same part always has the same bytes, so a result stored by a lease that then
    // expired is overwritten by an identical one.
    writeFileAtomically(partialPath(*s, info.round, info.part, info.parts), bytes);
    s->partialBytes += bytes.size();
  }
  scheduler_.complete(leaseId);
}

bool RadiositySolves::mergeIfComplete(Solve& s) {
  if (s.done || s.parts.empty()) return false;
  std::vector<scheduler::Task> parts;
  for (scheduler::TaskId id : s.parts) {
    parts.push_back(scheduler_.task(id));
    if (parts.back().state != scheduler::TaskState::Done) return false;
  }
  const auto started = std::chrono::steady_clock::now();
  struct Timer {
    double& total;
    std::chrono::steady_clock::time_point started;
    ~Timer() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
  } timer{s.mergeSeconds, started};
  std::vector<radiosity::RoundPartial> partials;
  for (const scheduler::Task& part : parts) {
    const auto info = scheduler::radiosityInfo(part);
    partials.push_back(radiosity::deserializeRoundPartial(
        toVector(readFile(partialPath(s, s.round, info.part, info.parts))), s.input, info.part,
        info.parts, s.patches()));
  }
  s.rounds->apply(radiosity::mergePartials(s.input, std::move(partials), s.patches()));
  s.history.push_back(s.rounds->unshotFraction());
  spdlog::debug("job {} radiosity solve {}: merged round {} ({} parts), unshot {:.4g}", s.job.id,
                s.index, s.round, parts.size(), s.rounds->unshotFraction());
  if (snapshots_ && !s.job.spec.radiosity_snapshots().empty()) {
    radiosity::SolveReport partial = s.rounds->report();
    partial.converged = s.rounds->done() && partial.converged;
    const auto solution =
        radiosity::makeSolution(s.problem.mesh, s.rounds->progress().state, partial, s.problem.key);
    try {
      snapshots_(s.job, s.frames.empty() ? s.job.frameStart : s.frames.front(),
                 toString(radiosity::serializeSolution(solution)), s.rounds->progress().shots);
    } catch (const std::exception& error) {
      spdlog::warn("job {}: radiosity snapshot after round {}: {}", s.job.id, s.round,
                   error.what());
    }
  }
  ++s.round;
  startRound(s);
  // The next round is recorded: a restart no longer needs this round's partials.
  for (const scheduler::Task& part : parts) {
    const auto info = scheduler::radiosityInfo(part);
    std::error_code ignored;
    fs::remove(partialPath(s, s.round - 1, info.part, info.parts), ignored);
  }
  return true;
}

bool RadiositySolves::advance() {
  std::lock_guard lock(mutex_);
  for (auto it = solves_.begin(); it != solves_.end(); ++it) {
    Solve& s = *it->second;
    if (s.done) continue;
    v1::JobState state;
    try {
      state = scheduler_.job(s.job.id).state;
    } catch (const scheduler::JobNotFound&) {
      continue;  // forgotten; close() lets go of it
    }
    // An ended job's solve waits where it is: a retried job carries on from there.
    if (state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED) continue;
    try {
      if (s.prepared && !s.begun) {
        begin(s);
        return true;
      }
      if (mergeIfComplete(s)) return true;
    } catch (const std::exception& error) {
      spdlog::error("job {} radiosity solve {}: {}", s.job.id, s.index, error.what());
      scheduler_.failJob(
          s.job.id, fmt::format("radiosity solve {} (frame {}), round {}: {}", s.index,
                                s.frames.empty() ? 0 : s.frames.front(), s.round, error.what()));
      return true;
    }
  }
  return false;
}

void RadiositySolves::close(const std::string& jobId) {
  std::lock_guard lock(mutex_);
  for (auto it = solves_.lower_bound({jobId, 0});
       it != solves_.end() && it->first.first == jobId;) {
    if (!it->second->published.empty()) blobs_.release(it->second->published);
    it = solves_.erase(it);
  }
}

void RadiositySolves::forget(const std::string& jobId) {
  close(jobId);
  std::lock_guard lock(mutex_);
  store_.forget(jobId);
  std::error_code ignored;
  fs::remove_all(directory_ / "partials" / jobId, ignored);
}

void RadiositySolves::fillAssignment(const scheduler::Task& task,
                                     v1::TaskAssignment& assignment) const {
  std::lock_guard lock(mutex_);
  if (task.kind == scheduler::TaskKind::Radiosity) {
    const auto info = scheduler::radiosityInfo(task);
    if (info.setup()) {
      assignment.set_radiosity_setup(true);
      if (const Solve* s = find(task.jobId, info.solve))
        assignment.set_radiosity_head_start_ms(
            headStartMs(s->job.spec, scheduler_.activeWorkers()));
      return;
    }
    const Solve* s = find(task.jobId, info.solve);
    if (!s || !info.shooter()) return;
    auto* shooter = assignment.mutable_radiosity();
    shooter->set_round_input_hash(info.round == s->round ? s->inputHash : "");
    shooter->set_solution_key(radiosity::keyToHex(s->problem.key));
    shooter->set_solve(info.solve);
    shooter->set_round(info.round);
    shooter->set_part(info.part);
    shooter->set_parts(info.parts);
    return;
  }
  for (auto it = solves_.lower_bound({task.jobId, 0});
       it != solves_.end() && it->first.first == task.jobId; ++it)
    if (std::find(it->second->frames.begin(), it->second->frames.end(), task.frame) !=
        it->second->frames.end())
      assignment.set_radiosity_solution_hash(it->second->solutionHash);
}

bool RadiositySolves::jobNeedsBlob(const std::string& jobId, const std::string& hash) const {
  if (hash.empty()) return false;
  std::lock_guard lock(mutex_);
  for (auto it = solves_.lower_bound({jobId, 0}); it != solves_.end() && it->first.first == jobId;
       ++it)
    if (it->second->inputHash == hash || it->second->solutionHash == hash) return true;
  return false;
}

void RadiositySolves::addStatus(v1::JobStatus& status) const {
  std::lock_guard lock(mutex_);
  for (auto it = solves_.lower_bound({status.job_id(), 0});
       it != solves_.end() && it->first.first == status.job_id(); ++it) {
    const Solve& s = *it->second;
    auto* line = status.add_radiosity();
    line->set_first_frame(s.frames.empty() ? 0 : s.frames.front());
    line->set_last_frame(s.frames.empty() ? 0 : s.frames.back());
    line->set_done(s.done);
    if (!s.rounds) {
      line->set_rounds_left_estimate(s.done ? 0.0 : -1.0);
      continue;
    }
    line->set_threshold(s.problem.settings.shootingThreshold);
    line->set_rounds(s.rounds->progress().rounds);
    line->set_shots(s.rounds->progress().shots);
    line->set_unshot_fraction(s.rounds->unshotFraction());
    line->set_rounds_left_estimate(
        line->done() ? 0.0 : roundsLeft(s.history, s.problem.settings.shootingThreshold));
  }
}

}  // namespace tessera::node
