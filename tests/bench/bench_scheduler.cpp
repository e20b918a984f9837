// Scheduler capacity: tasks leased and completed per second with many simulated workers that
// render nothing (goal: > 10,000/s, enough for a 1,000-node farm at ~10 s per tile).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "scheduler/manual_clock.h"
#include "scheduler/scheduler.h"
#include "scheduler/sqlite_job_store.h"

namespace {

using namespace tessera::scheduler;

JobRecord bigJob(int frames) {
  JobRecord job;
  job.spec.set_name("bench");
  job.spec.set_output_pattern("bench.####.exr");
  job.frameStart = 1;
  job.frameEnd = frames;
  job.width = 1920;
  job.height = 1080;
  job.tileSize = 32;  // 60 x 34 = 2040 tiles per frame
  job.samplesPerPixel = 16;
  job.channels = {"R", "G", "B", "A"};
  return job;
}

// state.range(0): 0 = no persistence, 1 = SQLite (WAL) on disk. range(1): simulated workers.
void BM_LeaseAndComplete(benchmark::State& state) {
  const bool persistent = state.range(0) == 1;
  const int workers = static_cast<int>(state.range(1));
  const auto directory = std::filesystem::temp_directory_path() /
                         ("tessera-bench-scheduler-" + std::to_string(getpid()));
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  ManualClock clock;
  std::unique_ptr<SqliteJobStore> store;
  if (persistent) store = std::make_unique<SqliteJobStore>(directory / "jobs.db");
  Scheduler scheduler(clock, store.get());
  // Four jobs competing for the workers, so fair share is part of every lease.
  for (int j = 0; j < 4; ++j) scheduler.submit(bigJob(8));
  std::vector<std::string> workerIds;
  for (int i = 0; i < workers; ++i) workerIds.push_back(fmt::format("w{}", i));
  // Every worker holds one lease; each iteration completes one and leases the next.
  std::vector<std::string> held(workers);
  for (int i = 0; i < workers; ++i) held[i] = scheduler.lease(workerIds[i])->lease.id;
  int next = 0;
  int64_t completed = 0;
  for (auto _ : state) {
    scheduler.complete(held[next]);
    auto grant = scheduler.lease(workerIds[next]);
    if (!grant) {
      state.SkipWithError("ran out of tasks; enlarge the jobs");
      break;
    }
    held[next] = grant->lease.id;
    next = (next + 1) % workers;
    ++completed;
    clock.advanceMs(1);
  }
  state.counters["tasks_per_s"] = benchmark::Counter(completed, benchmark::Counter::kIsRate);
  std::filesystem::remove_all(directory);
}

BENCHMARK(BM_LeaseAndComplete)
    ->Args({0, 1000})
    ->Args({1, 1000})
    ->Args({1, 100})
    ->Iterations(20000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
