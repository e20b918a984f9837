#pragma once
// Everything a master needs to know: where it listens, keeps its state, reads assets and writes
// frames; its tokens; its scheduling and limits.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "node/common/credentials.h"
#include "node/common/farm_limits.h"
#include "scheduler/file_ops.h"
#include "scheduler/scheduler.h"

namespace tessera::node {

struct MasterOptions {
  std::string listenAddress = "127.0.0.1:0";  // port 0: an ephemeral port (see port())
  std::filesystem::path dataDirectory;        // jobs.db (SQLite, WAL) and spool/
  std::filesystem::path outputRoot;           // every output path is confined to it
  std::filesystem::path assetRoot;            // every job's asset_root is confined to it
  std::string clientToken;                    // JobService calls must carry it
  std::string workerToken;                    // TaskService calls must carry it
  std::optional<TlsFiles> tls;
  scheduler::SchedulerOptions scheduling;
  uint32_t heartbeatIntervalMs = 2000;
  FarmLimits limits;
  // Ended jobs remembered (status, retry); older ones are forgotten, oldest first.
  uint32_t keepEndedJobs = 1000;
  // System calls of the tile spool; null: the real ones (tests inject failures here).
  std::shared_ptr<const scheduler::FileOps> spoolFileOps;
  // The state dies with the process (a local farm in its scratch directory): the job and
  // radiosity stores and the worker-session secret are kept in memory, and spooled tiles are
  // not forced to the disk. Nothing could resume from them after a crash, so writing them
  // durably only costs time.
  bool throwawayState = false;
  // HOST:PORT of the Prometheus /metrics endpoint; empty: not served.
  std::string metricsListen;
  // Serve /metrics without the client token (for a scraper on a trusted network).
  bool metricsNoAuth = false;
  // HOST:PORT of the web monitor; empty: not served.
  std::string monitorListen;
};

}  // namespace tessera::node
