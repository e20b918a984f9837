#include "node/master/master_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "node/master/metrics_text.h"
#include "node/master/undecodable_request_interceptor.h"

namespace tessera::node {

MasterServer::MasterServer(MasterOptions options) {
  if (options.clientToken.empty() || options.workerToken.empty())
    throw std::runtime_error("master: both a client token and a worker token are required");
  if (options.clientToken == options.workerToken)
    throw std::runtime_error("master: the client and worker tokens must differ");
  const std::string address = options.listenAddress;
  const int maxMessage = maxMessageBytes(options.limits);
  const auto credentials = serverCredentials(options.tls ? &*options.tls : nullptr);
  const std::string metricsAddress = options.metricsListen;
  const std::string metricsToken = options.metricsNoAuth ? "" : options.clientToken;
  const std::string monitorAddress = options.monitorListen;
  const std::string clientToken = options.clientToken;
  core_ = std::make_unique<MasterCore>(std::move(options), clock_);
  jobService_ = std::make_unique<JobService>(*core_);
  taskService_ = std::make_unique<TaskService>(*core_);
  grpc::EnableDefaultHealthCheckService(true);
  // Server reflection, so that grpcurl and grpc_cli can list and call the API without the
  // .proto files. It describes the schema only; every call still needs its token.
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(address, credentials, &port_);
  // A scene up to FarmLimits::maxSceneBytes fits in one SubmitJob (gRPC's default is 4 MiB).
  builder.SetMaxReceiveMessageSize(maxMessage);
  builder.SetMaxSendMessageSize(maxMessage);
  // Workers ping every 10 s to notice a dead link (workerChannelArguments); allow it.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 5000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.RegisterService(jobService_.get());
  builder.RegisterService(taskService_.get());
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<UndecodableRequestInterceptorFactory>());
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) throw std::runtime_error("master: cannot listen on " + address);
  server_->GetHealthCheckService()->SetServingStatus(true);
  if (!metricsAddress.empty())
    metrics_ = std::make_unique<MetricsEndpoint>(
        metricsAddress, metricsToken, [core = core_.get()] { return metricsText(*core); });
  if (!monitorAddress.empty())
    monitor_ = std::make_unique<WebMonitor>(*core_, monitorAddress, clientToken);
  housekeeper_ = std::thread([this] { housekeeping(); });
  spdlog::info("master listening on port {}", port_);
}

MasterServer::~MasterServer() {
  shutdown();
}

void MasterServer::housekeeping() {
  auto& scheduler = core_->scheduler();
  auto nextTidy = std::chrono::steady_clock::now();
  while (!stopping_ && !scheduler.waitsInterrupted()) {
    const uint64_t seen = scheduler.changeCount();
    scheduler.expireLeases();
    try {
      while (!stopping_ && core_->assembleNextFrame()) {
      }
      while (!stopping_ && core_->advanceRadiosity()) {
      }
    } catch (const scheduler::StoreError& error) {
      // The frame is assembled or the round merged; its commit is retried with the next one (a
      // full disk).
      spdlog::error("{}", error.what());
    }
    if (std::chrono::steady_clock::now() >= nextTidy) {
      try {
        core_->forgetOldJobs();
      } catch (const scheduler::StoreError& error) {
        spdlog::error("{}", error.what());  // retried with the next commit
      }
      core_->releaseEndedJobs();
      nextTidy = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    }
    scheduler.waitForChange(seen, std::chrono::milliseconds(100));
  }
}

void MasterServer::endLongPolls() {
  core_->scheduler().interruptWaits();
}

void MasterServer::shutdown() {
  if (stopping_.exchange(true)) return;
  endLongPolls();
  if (server_) {
    server_->GetHealthCheckService()->SetServingStatus(false);
    // A call still running at the deadline (an upload, an asset stream) is cancelled then.
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  }
  if (housekeeper_.joinable()) housekeeper_.join();
  metrics_.reset();
  monitor_.reset();
}

void MasterServer::wait() {
  if (server_) server_->Wait();
}

}  // namespace tessera::node
