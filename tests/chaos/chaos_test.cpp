// The chaos run: a master and several worker processes (the real `tessera` binary) render a
// multi-frame job while a seeded driver kills, stops and resumes them, restarts the master on
// the same data, fills and frees a small disk under the spool and degrades the network. The
// frames must be byte-identical to a clean run, tiles done must never go down, no temporary or
// partial file may be left and the job must not fail.
//
// Short mode (the default, and what CI runs): one job, about 40 s of chaos. Long mode:
// TESSERA_CHAOS_SECONDS=600 (jobs are submitted one after another until the time is up);
// TESSERA_CHAOS_SEED picks the seed. As root the disk and network faults join in; otherwise
// they are skipped and said so.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include "../farm/farm_fixture.h"
#include "../farm/render_reference.h"
#include "chaos_process.h"
#include "network_namespace.h"
#include "node/cli/farm_client.h"

namespace tessera::chaos {
namespace {

using Clock = std::chrono::steady_clock;

int envInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::atoi(value) : fallback;
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

std::string waitForLine(const std::filesystem::path& file, std::chrono::seconds limit) {
  const auto giveUp = Clock::now() + limit;
  while (Clock::now() < giveUp) {
    std::ifstream stream(file);
    std::string line;
    if (stream && std::getline(stream, line) && !line.empty()) return line;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return "";
}

// Files that must not outlive a finished job: temporaries, staging files, partial frames.
std::vector<std::string> leftovers(const std::filesystem::path& root) {
  std::vector<std::string> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root, error)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".staging") != std::string::npos ||
        name.find(".partial") != std::string::npos || name.find(".part") != std::string::npos)
      found.push_back(entry.path().string());
  }
  return found;
}

v1::JobSpec chaosJob(const std::string& output, int frames) {
  v1::JobSpec spec;
  spec.set_name("chaos");
  *spec.mutable_scene() = node::testing::tinyMotionScene(160, 96, 16);
  spec.set_frame_start(1);
  spec.set_frame_end(frames);
  spec.set_output_pattern(output);
  spec.set_write_preview(true);
  // A lease lost with its worker (killed, stopped past its lease, cut off) is charged to the
  // task, by design: a tile that kills its worker must fail in the end. At this run's fault
  // rate a task loses 4 leases in a row often enough to fail a 300 s run (seed 7 did), so the
  // job gets the most attempts a spec may ask for: the run tests loss, not that budget.
  spec.set_max_attempts(20);
  return spec;
}

// A farm of processes under one directory.
class ProcessFarm {
 public:
  ProcessFarm(std::filesystem::path root, int workers, NetworkNamespace* network)
      : root_(std::move(root)), network_(network) {
    std::filesystem::create_directories(root_ / "data" / "spool");
    std::filesystem::create_directories(root_ / "out");
    std::filesystem::create_directories(root_ / "assets");
    host_ = network_ ? network_->innerAddress() : "127.0.0.1";
    startMaster(host_ + ":0");
    for (int i = 0; i < workers; ++i) {
      workers_.push_back(std::make_unique<ChaosProcess>(
          std::vector<std::string>{"worker", "--master", address(), "--token", "worker-token",
                                   "--threads", "1", "--cache",
                                   (root_ / fmt::format("cache{}", i)).string()},
          root_ / fmt::format("worker{}.log", i)));
    }
  }

  void startMaster(const std::string& listen) {
    std::filesystem::remove(root_ / "port");
    master_ = std::make_unique<ChaosProcess>(
        std::vector<std::string>{
            "master", "--listen", listen, "--data", (root_ / "data").string(), "--output-root",
            (root_ / "out").string(), "--asset-root", (root_ / "assets").string(), "--port-file",
            (root_ / "port").string(), "--client-token", "client-token", "--worker-token",
            "worker-token", "--lease-seconds", "2", "--heartbeat-ms", "300"},
        root_ / "master.log", network_ ? network_->name() : "");
    port_ = waitForLine(root_ / "port", std::chrono::seconds(60));
  }
  void restartMaster() {
    master_->kill();
    startMaster(address());
  }

  std::string address() const { return host_ + ":" + port_; }
  node::FarmClient client(std::chrono::milliseconds timeout = std::chrono::seconds(2)) const {
    node::FarmClient client(address(), "client-token");
    client.setCallTimeout(timeout);
    return client;
  }
  ChaosProcess& master() { return *master_; }
  std::vector<std::unique_ptr<ChaosProcess>>& workers() { return workers_; }
  const std::filesystem::path& root() const { return root_; }
  bool portKnown() const { return !port_.empty(); }

 private:
  std::filesystem::path root_;
  NetworkNamespace* network_;
  std::string host_, port_;
  std::unique_ptr<ChaosProcess> master_;
  std::vector<std::unique_ptr<ChaosProcess>> workers_;
};

// Waits (bounded) for the job to end, tolerating a master that is down meanwhile.
v1::JobStatus waitForEnd(const ProcessFarm& farm, const std::string& id,
                         std::chrono::seconds limit) {
  const auto giveUp = Clock::now() + limit;
  v1::JobStatus last;
  while (Clock::now() < giveUp) {
    try {
      last = farm.client().status(id);
      if (last.state() == v1::JOB_DONE || last.state() == v1::JOB_FAILED ||
          last.state() == v1::JOB_CANCELLED)
        return last;
    } catch (const node::FarmCallError&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return last;
}

// The spool's disk: a tmpfs the driver fills and frees (root only).
class SpoolDisk {
 public:
  explicit SpoolDisk(std::filesystem::path directory) : directory_(std::move(directory)) {
    if (::geteuid() != 0) return;
    mounted_ = ::mount("tessera-chaos", directory_.c_str(), "tmpfs", 0, "size=8m") == 0;
    if (!mounted_)
      std::printf("chaos: cannot mount a tmpfs on the spool (%s): disk faults skipped\n",
                  std::strerror(errno));
  }
  ~SpoolDisk() {
    if (mounted_) ::umount2(directory_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  void fill() {
    std::ofstream filler(directory_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
    full_ = true;
  }
  void free() {
    std::error_code ignored;
    std::filesystem::remove(directory_ / "filler", ignored);
    full_ = false;
  }
  bool full() const { return full_; }

 private:
  std::filesystem::path directory_;
  bool mounted_ = false;
  bool full_ = false;
};

// Follows a job's status: tiles done must never go down, the job must never fail.
class Observer {
 public:
  Observer(const ProcessFarm& farm, std::string id)
      : farm_(farm), id_(std::move(id)), thread_([this] { loop(); }) {}
  ~Observer() {
    stop_ = true;
    thread_.join();
  }
  std::vector<std::string> violations() {
    std::lock_guard lock(mutex_);
    return violations_;
  }
  int observations() const { return observations_; }

 private:
  void loop() {
    uint64_t highest = 0;
    while (!stop_) {
      try {
        const v1::JobStatus status = farm_.client(std::chrono::milliseconds(500)).status(id_);
        ++observations_;
        std::lock_guard lock(mutex_);
        if (status.tiles_done() < highest)
          violations_.push_back(
              fmt::format("tiles done went from {} down to {}", highest, status.tiles_done()));
        highest = std::max<uint64_t>(highest, status.tiles_done());
        if (status.state() == v1::JOB_FAILED)
          violations_.push_back("job failed: " + status.error());
      } catch (const node::FarmCallError&) {  // the master is down or stopped right now
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  const ProcessFarm& farm_;
  std::string id_;
  std::atomic<bool> stop_{false};
  std::atomic<int> observations_{0};
  std::mutex mutex_;
  std::vector<std::string> violations_;
  std::thread thread_;
};

// One random fault at a time, each undone after a while; everything is undone by calm().
class Driver {
 public:
  Driver(ProcessFarm& farm, SpoolDisk& disk, NetworkNamespace* network, unsigned seed)
      : farm_(farm), disk_(disk), network_(network), random_(seed) {}

  void step() {
    const auto now = Clock::now();
    // Undo what is due.
    for (auto it = undo_.begin(); it != undo_.end();) {
      if (it->first > now) break;
      it->second();
      it = undo_.erase(it);
    }
    std::uniform_int_distribution<int> pick(0, 9);
    std::uniform_int_distribution<int> shortMs(300, 3000);
    auto& workers = farm_.workers();
    ChaosProcess& worker =
        *workers[std::uniform_int_distribution<size_t>(0, workers.size() - 1)(random_)];
    switch (pick(random_)) {
      case 0:
      case 1:
        worker.kill();
        ++counts_["worker SIGKILL"];
        later(shortMs(random_), [&worker] { worker.start(); });
        break;
      case 2:
      case 3:
        if (worker.stopped()) break;
        worker.signal(SIGSTOP);
        ++counts_["worker SIGSTOP"];
        later(shortMs(random_) * 2, [&worker] { worker.signal(SIGCONT); });  // often past a lease
        break;
      case 4:
        if (masterBusy_) break;
        farm_.restartMaster();
        ++counts_["master SIGKILL + restart"];
        break;
      case 5:
        if (masterBusy_) break;
        masterBusy_ = true;
        farm_.master().signal(SIGSTOP);
        ++counts_["master SIGSTOP"];
        later(shortMs(random_) * 2, [this] {
          farm_.master().signal(SIGCONT);
          masterBusy_ = false;
        });
        break;
      case 6:
      case 7:
        if (!disk_.mounted() || disk_.full()) break;
        disk_.fill();
        ++counts_["spool disk full"];
        later(shortMs(random_), [this] { disk_.free(); });
        break;
      case 8:
        if (!network_ || networkBad_) break;
        networkBad_ = true;
        network_->degrade(std::uniform_int_distribution<int>(20, 200)(random_),
                          std::uniform_int_distribution<int>(5, 30)(random_));
        ++counts_[network_->netem() ? "network delay + loss (netem)"
                                    : "network slow link, delay + drops (tbf)"];
        later(shortMs(random_) * 2, [this] {
          network_->heal();
          networkBad_ = false;
        });
        break;
      default:
        if (!network_ || networkBad_) break;
        networkBad_ = true;
        network_->cut();
        ++counts_["network cut"];
        later(shortMs(random_), [this] {
          network_->heal();
          networkBad_ = false;
        });
        break;
    }
  }

  void calm() {
    for (auto& [when, action] : undo_) action();
    undo_.clear();
    for (auto& worker : farm_.workers())
      if (!worker->alive()) worker->start();
  }

  std::string summary() const {
    std::string text;
    for (const auto& [what, count] : counts_) text += fmt::format("{} x{}; ", what, count);
    return text;
  }
  int faults() const {
    int total = 0;
    for (const auto& [what, count] : counts_) total += count;
    return total;
  }

 private:
  void later(int ms, std::function<void()> action) {
    undo_.emplace(Clock::now() + std::chrono::milliseconds(ms), std::move(action));
  }

  ProcessFarm& farm_;
  SpoolDisk& disk_;
  NetworkNamespace* network_;
  std::mt19937 random_;
  std::multimap<Clock::time_point, std::function<void()>> undo_;
  std::map<std::string, int> counts_;
  bool masterBusy_ = false, networkBad_ = false;
};

std::vector<std::string> frameFiles(int frames) {
  std::vector<std::string> files;
  for (int frame = 1; frame <= frames; ++frame) {
    files.push_back(fmt::format("chaos.{:04}.exr", frame));
    files.push_back(fmt::format("chaos.{:04}.png", frame));
  }
  return files;
}

void runChaos(const std::filesystem::path& base,
              const std::map<std::string, std::string>& reference, int frames, int chaosSeconds,
              unsigned seed, bool longMode);

void chaosTest() {
  const bool longMode = std::getenv("TESSERA_CHAOS_SECONDS") != nullptr;
  const int chaosSeconds = envInt("TESSERA_CHAOS_SECONDS", 40);
  const unsigned seed = static_cast<unsigned>(envInt("TESSERA_CHAOS_SEED", 20261215));
  const int frames = 6;
  const auto base = node::testing::scratch("chaos");
  std::printf("chaos: seed %u, %d s, %s\n", seed, chaosSeconds, longMode ? "long" : "short");

  // The clean run: the reference bytes.
  std::map<std::string, std::string> reference;
  {
    ProcessFarm clean(base / "clean", 2, nullptr);
    ASSERT_TRUE(clean.portKnown()) << readFile(base / "clean" / "master.log");
    const std::string id = clean.client().submit(chaosJob("chaos.####.exr", frames));
    const v1::JobStatus done = waitForEnd(clean, id, std::chrono::seconds(300));
    ASSERT_EQ(done.state(), v1::JOB_DONE) << done.error();
    for (const auto& file : frameFiles(frames))
      reference[file] = readFile(base / "clean" / "out" / file);
  }

  runChaos(base, reference, frames, chaosSeconds, seed, longMode);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(base);
}

void runChaos(const std::filesystem::path& base,
              const std::map<std::string, std::string>& reference, int frames, int chaosSeconds,
              unsigned seed, bool longMode) {
  std::unique_ptr<NetworkNamespace> network;
  if (::geteuid() == 0) {
    network = std::make_unique<NetworkNamespace>();
    if (!network->ready()) {
      std::printf("chaos: no network namespace (ip/tc unavailable): network faults skipped\n");
      network.reset();
    }
  } else {
    std::printf("chaos: not root: disk and network faults skipped\n");
  }
  const auto root = base / "chaos";
  std::filesystem::create_directories(root / "data" / "spool");
  SpoolDisk disk(root / "data" / "spool");
  ProcessFarm farm(root, 3, network.get());
  ASSERT_TRUE(farm.portKnown()) << readFile(root / "master.log");
  Driver driver(farm, disk, network.get(), seed);

  const auto chaosEnds = Clock::now() + std::chrono::seconds(chaosSeconds);
  std::mt19937 pauses(seed + 1);
  int jobs = 0;
  do {
    const std::string output = fmt::format("run{}/chaos.####.exr", jobs);
    std::string id;
    for (int attempt = 0; attempt < 100 && id.empty(); ++attempt) {
      try {
        id = farm.client(std::chrono::seconds(10)).submit(chaosJob(output, frames));
      } catch (const node::FarmCallError&) {  // the master restarts or is stopped
        driver.calm();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    ASSERT_FALSE(id.empty()) << readFile(root / "master.log");
    ++jobs;
    Observer observer(farm, id);
    v1::JobStatus status;
    while (Clock::now() < chaosEnds) {
      driver.step();
      std::this_thread::sleep_for(
          std::chrono::milliseconds(std::uniform_int_distribution<int>(150, 600)(pauses)));
      try {
        status = farm.client(std::chrono::milliseconds(500)).status(id);
        if (status.state() == v1::JOB_DONE) break;
      } catch (const node::FarmCallError&) {
      }
    }
    driver.calm();
    status = waitForEnd(farm, id, std::chrono::seconds(180));
    ASSERT_EQ(status.state(), v1::JOB_DONE)
        << status.error() << "\nfaults: " << driver.summary() << "\nmaster log:\n"
        << readFile(root / "master.log").substr(0, 20000);
    for (const auto& violation : observer.violations()) ADD_FAILURE() << violation;
    EXPECT_GT(observer.observations(), 0);
    for (const auto& file : frameFiles(frames))
      EXPECT_TRUE(readFile(root / "out" / fmt::format("run{}", jobs - 1) / file) ==
                  reference.at(file))
          << file << " differs from the clean run (job " << id << ")";
    std::printf("chaos: job %s done after faults: %s\n", id.c_str(), driver.summary().c_str());
  } while (longMode && Clock::now() < chaosEnds);

  EXPECT_GT(driver.faults(), 0);
  // Finished jobs leave no spool, and nothing temporary or partial stays anywhere.
  const auto giveUp = Clock::now() + std::chrono::seconds(10);
  while (!leftovers(root / "data").empty() && Clock::now() < giveUp)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(leftovers(root / "out"), std::vector<std::string>{});
  EXPECT_EQ(leftovers(root / "data"), std::vector<std::string>{});
  std::printf("chaos: %d job(s), faults: %s\n", jobs, driver.summary().c_str());
}

TEST(Chaos, SeededFaultsNeitherChangeNorLoseNorFailTheFrames) {
  chaosTest();
}

}  // namespace
}  // namespace tessera::chaos
