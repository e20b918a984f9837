#pragma once
// A master and one worker as `tessera` processes on loopback, for tests of the command line as a
// user runs it (`tessera submit ...` against a real cluster).
#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "child_process.h"
#include "farm_fixture.h"

namespace tessera::node::testing {

class ProcessFarm {
 public:
  // `assetRoot` empty: root/assets.
  explicit ProcessFarm(const std::string& name, std::filesystem::path assetRoot = {})
      : root(scratch(name)), assets(assetRoot.empty() ? root / "assets" : std::move(assetRoot)) {
    std::filesystem::create_directories(assets);
    master = std::make_unique<ChildProcess>(
        std::vector<std::string>{"master", "--listen", "127.0.0.1:0", "--data",
                                 (root / "data").string(), "--output-root", (root / "out").string(),
                                 "--asset-root", assets.string(), "--port-file",
                                 (root / "port").string()},
        root / "master.log", environment);
    const std::string port = waitForFile(root / "port");
    address = "127.0.0.1:" + port;
    if (port.empty()) return;
    worker = std::make_unique<ChildProcess>(
        std::vector<std::string>{"worker", "--master", address, "--threads", "1", "--cache",
                                 (root / "cache").string()},
        root / "worker.log", environment);
  }
  ~ProcessFarm() {
    if (worker) worker->kill(SIGTERM);
    worker.reset();
    if (master) master->kill(SIGTERM);
    master.reset();
    std::filesystem::remove_all(root);
  }
  bool started() const { return address != "127.0.0.1:"; }

  // Runs a client verb against this master and waits for it.
  struct Run {
    int exitCode;
    std::string output;
  };
  Run tessera(std::vector<std::string> args, const std::string& log) {
    args.push_back("--master");
    args.push_back(address);
    ChildProcess child(args, root / (log + ".log"), environment);
    const int code = child.wait();
    return {code, child.output()};
  }
  // Runs a verb that needs no master.
  Run local(const std::vector<std::string>& args, const std::string& log) {
    ChildProcess child(args, root / (log + ".log"), environment);
    const int code = child.wait();
    return {code, child.output()};
  }

  std::filesystem::path writeScene(const v1::Scene& scene, const std::string& name = "scene.json") {
    std::string json;
    google::protobuf::util::MessageToJsonString(scene, &json);
    const auto file = assets / name;
    std::ofstream(file) << json;
    return file;
  }

  std::filesystem::path root, assets;
  std::string address;
  std::vector<std::string> environment{"TESSERA_CLIENT_TOKEN=client-token",
                                       "TESSERA_WORKER_TOKEN=worker-token"};
  std::unique_ptr<ChildProcess> master, worker;
};

}  // namespace tessera::node::testing
