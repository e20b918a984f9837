#pragma once
// The master's Prometheus /metrics endpoint: job, task and worker gauges read from the
// scheduler when scraped, and event counters the services bump. Served over plain HTTP by
// civetweb, behind the client token (Authorization: Bearer TOKEN) unless opened explicitly.
#include <prometheus/counter.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <string>

class CivetServer;

namespace tessera::node {

class MasterCore;

class MasterMetrics {
 public:
  // Listens on `address` (HOST:PORT; port 0 picks a free one). An empty `bearerToken` serves
  // /metrics to anyone. Throws std::runtime_error when the address cannot be bound.
  MasterMetrics(MasterCore& core, const std::string& address, std::string bearerToken);
  ~MasterMetrics();
  MasterMetrics(const MasterMetrics&) = delete;
  MasterMetrics& operator=(const MasterMetrics&) = delete;

  int port() const { return port_; }
  // The text exposition of every metric, as /metrics serves it.
  std::string render() const;

  void frameAssembled(double seconds) { assemblySeconds_->Observe(seconds); }

 private:
  class Handler;
  class SchedulerGauges;

  MasterCore& core_;
  std::string bearerToken_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<SchedulerGauges> gauges_;
  prometheus::Histogram* assemblySeconds_ = nullptr;
  std::unique_ptr<Handler> handler_;
  std::unique_ptr<CivetServer> server_;
  int port_ = 0;
};

}  // namespace tessera::node
