// Scheduler capacity: tasks leased and completed per second with many simulated workers that
// render nothing (goal: > 10,000/s, enough for a 1,000-node farm at ~10 s per tile), and the
// same with concurrent completions sharing SQLite commits (group commit; goal: > 30,000/s of
// wall time on disk).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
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

// state.range(0): threads completing concurrently, as the master's upload handlers do.
// state.range(1): 0 = no store, 1 = SQLite (WAL, on disk) where a sync commits whatever has
// ended when its turn comes, 2 = SQLite where the leading sync gathers the next group first,
// locking the file per transaction, 3 = the same holding the file's lock throughout (the
// default). 1000 workers split between the threads.
void BM_ConcurrentCompletions(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int storeKind = static_cast<int>(state.range(1));
  const int workers = 1000;
  const auto directory = std::filesystem::temp_directory_path() /
                         ("tessera-bench-group-commit-" + std::to_string(getpid()));
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  ManualClock clock;
  std::unique_ptr<SqliteJobStore> store;
  if (storeKind > 0)
    store = std::make_unique<SqliteJobStore>(
        directory / "jobs.db",
        SqliteJobStore::Options{
            .gatherLimit = std::chrono::microseconds(storeKind >= 2 ? 500 : 0),
            .exclusiveLock = storeKind == 3,
        });
  // Destroyed before the store, which it hands its last leases to.
  auto scheduler = std::make_unique<Scheduler>(clock, store.get());
  for (int j = 0; j < 4; ++j) scheduler->submit(bigJob(8));
  std::vector<std::string> workerIds, held(workers);
  for (int i = 0; i < workers; ++i) {
    workerIds.push_back(fmt::format("w{}", i));
    held[i] = scheduler->lease(workerIds[i])->lease.id;
  }
  const int perThread = 24000 / threads;
  int64_t completed = 0;
  bool ranOut = false;
  timespec cpuBefore{}, cpuAfter{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpuBefore);
  const uint64_t commitsBefore = store ? store->commits() : 0;
  for (auto _ : state) {
    std::vector<std::thread> pool;
    std::atomic<bool> empty{false};
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (int n = 0; n < perThread; ++n) {
          const int w = t + (n % (workers / threads)) * threads;
          scheduler->complete(held[w]);
          auto grant = scheduler->lease(workerIds[w]);
          if (!grant) {
            empty = true;
            return;
          }
          held[w] = grant->lease.id;
        }
      });
    for (auto& thread : pool) thread.join();
    if (empty) ranOut = true;
    completed += static_cast<int64_t>(perThread) * threads;
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpuAfter);
  if (ranOut) state.SkipWithError("ran out of tasks; enlarge the jobs");
  const double cpuSeconds = static_cast<double>(cpuAfter.tv_sec - cpuBefore.tv_sec) +
                            static_cast<double>(cpuAfter.tv_nsec - cpuBefore.tv_nsec) * 1e-9;
  // Wall rate (the benchmark runs on real time), CPU rate of all threads, and grouping.
  state.counters["tasks_per_s"] = benchmark::Counter(completed, benchmark::Counter::kIsRate);
  state.counters["tasks_per_cpu_s"] = static_cast<double>(completed) / cpuSeconds;
  if (store)
    state.counters["tasks_per_commit"] =
        static_cast<double>(completed) / static_cast<double>(store->commits() - commitsBefore);
  scheduler.reset();
  store.reset();
  std::filesystem::remove_all(directory);
}

BENCHMARK(BM_ConcurrentCompletions)
    ->ArgsProduct({{1, 4, 16, 64}, {0, 1, 2, 3}})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
