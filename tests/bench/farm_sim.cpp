// The 1,000-worker farm simulation around the real scheduler (see farm_sim.h). Prints the
// makespan against the ideal, the scheduler's CPU, memory, store writes, lease expiries, lost
// work and fairness; writes the utilisation over time as CSV for gnuplot.
//
//   build/tests/bench/farm_sim [--workers N] [--frames N] [--store sqlite|null]
//                              [--lease-ms MS] [--backup-ms MS|0] [--csv FILE] [--seed N]
#include "tests/bench/farm_sim.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

using namespace tessera;

namespace {

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr,
               "farm_sim: %s\nusage: farm_sim [--workers N] [--frames N] [--store sqlite|null] "
               "[--lease-ms MS] [--backup-ms MS|0] [--csv FILE] [--seed N]\n",
               message);
  std::exit(2);
}

long number(const char* text, const char* flag) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (!text[0] || *end || value <= 0)
    usage(fmt::format("{}: expected a positive integer, got '{}'", flag, text).c_str());
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  farmsim::SimConfig config;
  int frames = 240;
  std::string store = "sqlite", csv;
  for (int i = 1; i < argc; ++i) {
    const char* flag = argv[i];
    if (i + 1 >= argc) usage(fmt::format("{}: missing value", flag).c_str());
    const char* value = argv[++i];
    if (!std::strcmp(flag, "--workers"))
      config.workers = static_cast<int>(number(value, flag));
    else if (!std::strcmp(flag, "--frames"))
      frames = static_cast<int>(number(value, flag));
    else if (!std::strcmp(flag, "--lease-ms"))
      config.scheduling.leaseDurationMs = number(value, flag);
    else if (!std::strcmp(flag, "--backup-ms"))
      config.scheduling.backupMinAgeMs = std::strcmp(value, "0") ? number(value, flag) : 0;
    else if (!std::strcmp(flag, "--seed"))
      config.seed = static_cast<uint64_t>(number(value, flag));
    else if (!std::strcmp(flag, "--csv"))
      csv = value;
    else if (!std::strcmp(flag, "--store")) {
      store = value;
      if (store != "sqlite" && store != "null") usage("--store: expected sqlite or null");
    } else {
      usage(fmt::format("unknown option {}", flag).c_str());
    }
  }
  config.sqlite = store == "sqlite";
  const auto directory =
      std::filesystem::temp_directory_path() / ("tessera-farm-sim-" + std::to_string(getpid()));
  if (config.sqlite) {
    std::filesystem::create_directories(directory);
    config.databasePath = directory / "jobs.db";
  }
  // The main sequence, then jobs of other priorities arriving while it runs.
  config.jobs = {
      {"shot-a", 0, frames, 1920, 1080, 64, 1},
      {"shot-b", 120'000, std::max(1, frames / 5), 1920, 1080, 64, 2},
      {"preview", 300'000, std::max(1, frames / 20), 960, 540, 64, 4},
      {"lookdev", 450'000, std::max(1, frames / 10), 1280, 720, 64, 1},
  };
  farmsim::FarmSimulation simulation(config);
  const farmsim::SimResult r = simulation.run();
  std::filesystem::remove_all(directory);

  const uint64_t tasks = r.tileTasks;
  fmt::print("farm_sim: {} workers, store {}, lease {} ms, seed {}\n", config.workers, store,
             config.scheduling.leaseDurationMs, config.seed);
  fmt::print("  finished            {}\n", r.finished && r.allJobsDone ? "yes" : "NO");
  fmt::print("  tile tasks          {} accepted {} (duplicates {}, not done {})\n", tasks,
             r.acceptedTiles, r.duplicateAccepts, r.tilesNotDone.size());
  fmt::print(
      "  makespan            {:.1f} s; ideal {:.1f} s (work/speed {:.1f}, critical path "
      "{:.1f}); ratio {:.3f}\n",
      r.makespanS, r.idealS, r.workOverSpeedS, r.criticalPathS, r.makespanS / r.idealS);
  fmt::print(
      "  farm busy           {:.0f} worker-s; lost {:.0f} worker-s ({:.3f}%), of which "
      "{:.0f} worker-s in {} backup copies that lost the race\n",
      r.farmBusyS, r.lostWorkS, 100.0 * r.lostWorkS / r.farmBusyS, r.supersededWorkS,
      r.supersededTasks);
  fmt::print(
      "  lease expiries      {} (vanished workers); failed tasks {}; refused uploads {} "
      "(healthy workers {})\n",
      r.leaseExpiries, r.failedTasks, r.refusedUploads, r.refusedHealthyUploads);
  fmt::print(
      "  scheduler CPU       {:.2f} s in {} calls: {:.1f} us per tile task; {:.4f}% of the "
      "farm's render time; {:.2f}% of one core over the makespan\n",
      r.schedulerCpuS, r.schedulerCalls, 1e6 * r.schedulerCpuS / tasks,
      100.0 * r.schedulerCpuS / r.farmBusyS, 100.0 * r.schedulerCpuS / r.makespanS);
  if (config.sqlite)
    fmt::print(
        "  store               {} rows in {} batches: {:.0f} rows/s, {:.0f} batches/s of "
        "simulated time\n",
        r.storeRows, r.storeBatches, r.storeRows / r.makespanS, r.storeBatches / r.makespanS);
  fmt::print("  peak RSS            {:.0f} MB; wall {:.1f} s\n", r.peakRssMb, r.wallS);
  for (const auto& job : r.jobs)
    fmt::print(
        "  job {:8} prio {} tiles {:6} arrives {:5.0f} s ends {:6.1f} s; share/fair mean "
        "{:.3f} [{:.2f}, {:.2f}] over {} samples\n",
        job.name, job.priority, job.tiles, job.arriveMs / 1000.0, job.endMs / 1000.0,
        job.fairShareRatio, job.minRatio, job.maxRatio, job.contendedSamples);
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "# seconds busy_fraction";
    for (const auto& job : r.jobs) out << ' ' << job.name;
    out << '\n';
    for (const auto& point : r.utilisation) {
      out << point.seconds << ' ' << point.busyFraction;
      for (int running : point.runningByJob) out << ' ' << running;
      out << '\n';
    }
  }
  return r.finished && r.allJobsDone && r.duplicateAccepts == 0 && r.tilesNotDone.empty() ? 0 : 1;
}
