#pragma once
// The master's Prometheus /metrics endpoint: plain HTTP served by civetweb, behind the client
// token (Authorization: Bearer TOKEN) unless opened explicitly. Each scrape renders the text
// anew (metrics_text.h), so no value is ever stale.
#include <functional>
#include <memory>
#include <string>

class CivetServer;

namespace tessera::node {

class MetricsEndpoint {
 public:
  // Listens on `address` (HOST:PORT; port 0 picks a free one). An empty `bearerToken` serves
  // /metrics to anyone. Throws std::runtime_error when the address cannot be bound.
  MetricsEndpoint(const std::string& address, std::string bearerToken,
                  std::function<std::string()> render);
  // Returns once no scrape is being answered.
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  int port() const { return port_; }

 private:
  class Handler;

  std::unique_ptr<Handler> handler_;
  std::unique_ptr<CivetServer> server_;
  int port_ = 0;
};

}  // namespace tessera::node
