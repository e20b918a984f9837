#pragma once
// A running master: the gRPC server (JobService, TaskService, grpc.health.v1) around a
// MasterCore, plus the housekeeping thread that expires leases and assembles finished frames.
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <thread>

#include "node/master/job_service.h"
#include "node/master/master_core.h"
#include "node/master/metrics_endpoint.h"
#include "node/master/task_service.h"
#include "node/master/web_monitor.h"
#include "scheduler/clock.h"

namespace tessera::node {

class MasterServer {
 public:
  // Starts listening; throws std::runtime_error when the address cannot be bound or the
  // options are incomplete (both tokens are required).
  explicit MasterServer(MasterOptions options);
  ~MasterServer();
  MasterServer(const MasterServer&) = delete;
  MasterServer& operator=(const MasterServer&) = delete;

  int port() const { return port_; }
  MasterCore& core() { return *core_; }
  // The /metrics port; 0 when MasterOptions::metricsListen is empty.
  int metricsPort() const { return metrics_ ? metrics_->port() : 0; }
  // The web monitor's port; 0 when MasterOptions::monitorListen is empty.
  int monitorPort() const { return monitor_ ? monitor_->port() : 0; }
  // Ends the long polls (LeaseTask answers at once without a task, WatchJob with UNAVAILABLE)
  // and housekeeping, while calls are still answered: a local farm calls it before it stops
  // its workers, so that none waits out a poll. Idempotent.
  void endLongPolls();
  // Ends the long polls, stops accepting calls, finishes the ones in flight, stops
  // housekeeping. Idempotent.
  void shutdown();
  // Blocks until shutdown() is called from another thread.
  void wait();

 private:
  void housekeeping();

  scheduler::SystemClock clock_;
  std::unique_ptr<MasterCore> core_;
  std::unique_ptr<JobService> jobService_;
  std::unique_ptr<TaskService> taskService_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsEndpoint> metrics_;
  std::unique_ptr<WebMonitor> monitor_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread housekeeper_;
};

}  // namespace tessera::node
