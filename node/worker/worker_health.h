#pragma once
// A worker's grpc.health.v1 server (--health-listen). The whole server ("") and "readiness"
// are SERVING only while the worker is registered with a reachable master, so a load balancer
// or Kubernetes readiness probe sees a cut-off worker as not ready; "liveness" is SERVING for
// as long as the process runs, so a master outage does not get every worker restarted.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

namespace tessera::node {

class WorkerHealth {
 public:
  static constexpr const char* kLiveness = "liveness";
  static constexpr const char* kReadiness = "readiness";

  // Listens on `address` (HOST:PORT, plaintext); throws std::runtime_error when it cannot.
  // Starts NOT_SERVING for readiness until setMasterReachable(true).
  explicit WorkerHealth(const std::string& address);
  ~WorkerHealth();
  WorkerHealth(const WorkerHealth&) = delete;
  WorkerHealth& operator=(const WorkerHealth&) = delete;

  void setMasterReachable(bool reachable);

 private:
  std::unique_ptr<grpc::CallbackGenericService> unimplemented_;
  std::unique_ptr<grpc::Server> server_;
};

}  // namespace tessera::node
