#include "node/worker/worker_health.h"

#include <grpcpp/generic/async_generic_service.h>
#include <grpcpp/health_check_service_interface.h>

#include <stdexcept>

namespace tessera::node {

WorkerHealth::WorkerHealth(const std::string& address)
    : unimplemented_(std::make_unique<grpc::CallbackGenericService>()) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, grpc::InsecureServerCredentials());
  // The health service needs a server that polls for calls; a generic service that answers
  // UNIMPLEMENTED to every other method gives it one without naming any farm API.
  builder.RegisterCallbackGenericService(unimplemented_.get());
  server_ = builder.BuildAndStart();
  if (!server_) throw std::runtime_error("worker: cannot listen on " + address + " for health");
  server_->GetHealthCheckService()->SetServingStatus(kLiveness, true);
  setMasterReachable(false);
}

WorkerHealth::~WorkerHealth() {
  server_->GetHealthCheckService()->SetServingStatus(false);
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
}

void WorkerHealth::setMasterReachable(bool reachable) {
  auto* health = server_->GetHealthCheckService();
  health->SetServingStatus("", reachable);
  health->SetServingStatus(kReadiness, reachable);
}

}  // namespace tessera::node
