// A radiosity solve's rounds on a simulated farm of P workers, driven through the real scheduler
// (scheduler::Scheduler with its ManualClock, the radiosity gate of the task graph, the shooter
// tasks of radiosityRoundTasks, leases and completions). Only the costs are modelled, from what
// tests/bench/radiosity_farm.sh measured on the local farm (docs/PERFORMANCE.md):
//   - a part of a round costs fixed + perPatchPart * patches (clear, encode and ship a
//     patch-sized result) + shots * (perShot + perShotPatch * patches) on the worker;
//   - the master merges a round serially in mergePerPatch * patches (today dominated by writing
//     the whole progress as a durable blob after every round), then adds the next round;
//   - each message pays a one-way latency, and transfers a bandwidth.
// The master splits a round into one part per active worker, at most one per shooter, as
// RadiositySolves does. Prints the solve time, the speed-up and efficiency against one worker.
//
//   build/tests/bench/farm_sim_radiosity [--patches N] [--rounds N] [--shooters K]
//                                        [--merge-us-per-patch X] [--latency-ms X]
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include "scheduler/manual_clock.h"
#include "scheduler/radiosity_task.h"
#include "scheduler/scheduler.h"

using namespace tessera;

namespace {

struct Costs {
  int patches = 4064;
  int rounds = 672;   // rounds the solve takes (measured: Cornell box, 4,064 patches)
  int shooters = 16;  // per round
  double fixedPartMs = 0.5;
  double perPatchPartUs = 1.8;  // 2 workers cost 4.9 s more CPU over 672 rounds at 4,064 patches
  double perShotMs = 0.75, perShotPatchUs = 0.169;  // fitted to 1k, 4k and 16k patches
  double mergeUsPerPatch = 0.55;  // 1.5 s over 672 rounds at 4,064 patches (2.8 at 16k)
  double latencyMs = 0.25;        // one way, a LAN
  double bytesPerUs = 125;        // 1 Gbit/s
  double inputBytes = 900;        // a round's input, per part
  double resultBytesPerPatch = 26;
};

struct Outcome {
  double solveS = 0;
  int rounds = 0, partsPerRound = 0;
  uint64_t leases = 0;
  double schedulerCalls = 0;
};

// One solve with `workers` workers; events in simulated microseconds.
Outcome simulate(const Costs& costs, int workers) {
  scheduler::ManualClock clock;
  scheduler::Scheduler scheduler(clock, nullptr);
  scheduler::JobRecord job;
  job.spec.set_name("radiosity");
  job.spec.set_output_pattern("r.####.exr");
  job.frameStart = job.frameEnd = 1;
  job.width = job.height = 64;
  job.tileSize = 64;
  job.channels = {"R", "G", "B", "A"};
  job.radiositySolves = {{1}};
  const std::string jobId = scheduler.submit(job);
  const auto gates = scheduler.tasksOfKind(jobId, scheduler::TaskKind::Radiosity);
  const scheduler::TaskId gate = gates.at(0).id;

  enum Kind { Poll, Done, Merged };
  struct Event {
    double atUs;
    uint64_t seq;
    Kind kind;
    int worker;
    std::string lease;
    bool operator>(const Event& o) const { return atUs != o.atUs ? atUs > o.atUs : seq > o.seq; }
  };
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events;
  uint64_t seq = 0;
  double nowUs = 0;
  auto at = [&](double us, Kind kind, int worker, std::string lease = {}) {
    events.push(Event{us, seq++, kind, worker, std::move(lease)});
  };
  auto advanceTo = [&](double us) {
    nowUs = us;
    const int64_t ms = static_cast<int64_t>(us / 1000);
    if (ms > clock.nowMs()) clock.advanceMs(ms - clock.nowMs());
  };
  const double latencyUs = costs.latencyMs * 1000;
  const double n = costs.patches;
  Outcome outcome;
  std::vector<int> waiting;  // long polls the master answers when tasks appear
  std::vector<scheduler::TaskId> parts;
  int round = 0;
  bool solved = false;

  auto startRound = [&] {
    const int wanted = std::max(1, scheduler.activeWorkers());
    parts.clear();
    for (const auto& task : scheduler.addTasks(
             jobId, scheduler::radiosityRoundTasks(jobId, 0, 1, round,
                                                   static_cast<uint32_t>(costs.shooters), wanted)))
      parts.push_back(task.id);
    outcome.partsPerRound = std::max(outcome.partsPerRound, static_cast<int>(parts.size()));
    for (int w : waiting) at(nowUs + latencyUs, Poll, w);
    waiting.clear();
  };

  for (int w = 0; w < workers; ++w) at(0, Poll, w);
  // Every worker asks once before the first round, so the master splits it for all of them.
  bool started = false;
  while (!events.empty() && !solved) {
    Event event = events.top();
    events.pop();
    advanceTo(event.atUs);
    const std::string worker = fmt::format("w{}", event.worker);
    if (event.kind == Poll) {
      auto grant = scheduler.lease(worker);
      if (!grant) {
        waiting.push_back(event.worker);
        if (!started && static_cast<int>(waiting.size()) == workers) {
          started = true;
          startRound();
        }
        continue;
      }
      ++outcome.leases;
      const auto info = scheduler::radiosityInfo(grant->task);
      const int shots = costs.shooters / info.parts + (info.part < costs.shooters % info.parts);
      const double computeUs = costs.fixedPartMs * 1000 + costs.perPatchPartUs * n +
                               shots * (costs.perShotMs * 1000 + costs.perShotPatchUs * n);
      const double transferUs =
          (costs.inputBytes + costs.resultBytesPerPatch * n) / costs.bytesPerUs;
      at(nowUs + latencyUs + computeUs + transferUs + latencyUs, Done, event.worker,
         grant->lease.id);
    } else if (event.kind == Done) {
      scheduler.complete(event.lease);
      at(nowUs + latencyUs, Poll, event.worker);
      bool all = true;
      for (auto id : parts) all = all && scheduler.task(id).state == scheduler::TaskState::Done;
      if (all) at(nowUs + costs.mergeUsPerPatch * n, Merged, -1);
    } else {
      ++round;
      if (round >= costs.rounds) {
        scheduler.finishMasterTask(gate);
        solved = true;
      } else {
        startRound();
      }
    }
  }
  outcome.solveS = nowUs * 1e-6;
  outcome.rounds = round;
  return outcome;
}

[[noreturn]] void usage(const std::string& message) {
  std::fprintf(stderr,
               "farm_sim_radiosity: %s\nusage: farm_sim_radiosity [--patches N] [--rounds N] "
               "[--shooters K] [--merge-us-per-patch X] [--latency-ms X]\n",
               message.c_str());
  std::exit(2);
}

double positive(const char* text, const char* flag) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (!text[0] || *end || !(value > 0) || value > 1e9)
    usage(fmt::format("{}: expected a positive number, got '{}'", flag, text));
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  Costs costs;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage(flag + ": expected a value");
    const double value = positive(argv[++i], flag.c_str());
    if (flag == "--patches")
      costs.patches = static_cast<int>(value);
    else if (flag == "--rounds")
      costs.rounds = static_cast<int>(value);
    else if (flag == "--shooters")
      costs.shooters = static_cast<int>(value);
    else if (flag == "--merge-us-per-patch")
      costs.mergeUsPerPatch = value;
    else if (flag == "--latency-ms")
      costs.latencyMs = value;
    else
      usage("unknown flag " + flag);
  }
  std::printf(
      "patches %d, rounds %d, %d shooters per round, merge %.2f us/patch, latency %.2f ms\n",
      costs.patches, costs.rounds, costs.shooters, costs.mergeUsPerPatch, costs.latencyMs);
  std::printf("%8s %8s %10s %9s %11s\n", "workers", "parts", "solve s", "speed-up", "efficiency");
  double one = 0;
  for (int workers : {1, 2, 8, 64, 512}) {
    const Outcome outcome = simulate(costs, workers);
    if (outcome.rounds != costs.rounds) usage("the solve did not end (a simulation fault)");
    if (workers == 1) one = outcome.solveS;
    std::printf("%8d %8d %10.2f %9.2f %11.2f\n", workers, outcome.partsPerRound, outcome.solveS,
                one / outcome.solveS, one / outcome.solveS / workers);
  }
  return 0;
}
