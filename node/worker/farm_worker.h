#pragma once
// A worker node: registers with the master, pulls tile tasks (the next one is leased while the
// current one renders), keeps its leases alive, renders with its TileBackend, encodes each
// tile as an in-memory EXR and streams it back in chunks while the next tile renders (one tile
// at most waits to be sent). A lease the master calls off stops its render promptly.
#include <grpcpp/support/channel_arguments.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "node/worker/tile_backend.h"

namespace tessera::node {

struct WorkerOptions {
  std::string masterAddress;              // HOST:PORT
  std::string token;                      // the worker token
  std::filesystem::path rootCertificate;  // empty: plaintext
  int threads = 0;                        // render threads (0: every core)
  std::filesystem::path cacheDirectory;   // scene and asset cache
  std::string hostname;                   // for the master's logs; empty: gethostname()
  std::shared_ptr<TileBackend> backend;   // null: the renderer library
  uint32_t leaseWaitMs = 1000;            // long-poll time of one LeaseTask call
  bool prefetch = true;                   // lease the next task while rendering
  // Told true once registered with the master, false whenever the master cannot be reached.
  std::function<void(bool)> onMasterReachable;
};

struct WorkerCounters {
  std::atomic<uint64_t> tilesRendered{0};
  std::atomic<uint64_t> tilesAccepted{0};
  std::atomic<uint64_t> tilesRefused{0};
  std::atomic<uint64_t> tilesCancelled{0};
  std::atomic<uint64_t> blobsFetched{0};
  std::atomic<uint64_t> uploadRetries{0};
  std::atomic<uint64_t> radiosityPartsShot{0};
};

// Channel settings of a worker: fast reconnect after an outage, keepalive pings.
grpc::ChannelArguments workerChannelArguments();

class FarmWorker {
 public:
  explicit FarmWorker(WorkerOptions options);
  ~FarmWorker();

  // Works until `stop` is set. Returns 0, or 2 when the master refuses the token. An
  // unreachable master is retried (a restarted master is picked up again).
  int run(const std::atomic<bool>& stop);
  const WorkerCounters& counters() const { return counters_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  WorkerCounters counters_;
};

}  // namespace tessera::node
