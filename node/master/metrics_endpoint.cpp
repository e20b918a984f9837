#include "node/master/metrics_endpoint.h"

#include <CivetServer.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "node/common/same_secret.h"

namespace tessera::node {
namespace {

void reply(mg_connection* connection, const char* status, const char* extraHeaders,
           const std::string& contentType, const std::string& body) {
  mg_printf(connection,
            "HTTP/1.1 %s\r\n%sContent-Type: %s\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nConnection: close\r\n\r\n",
            status, extraHeaders, contentType.c_str(), body.size());
  mg_write(connection, body.data(), body.size());
}

}  // namespace

class MetricsEndpoint::Handler : public CivetHandler {
 public:
  Handler(std::string bearerToken, std::function<std::string()> render)
      : expected_(bearerToken.empty() ? "" : "Bearer " + bearerToken), render_(std::move(render)) {}

  bool handleGet(CivetServer*, mg_connection* connection) override {
    if (!expected_.empty()) {
      const char* header = mg_get_header(connection, "Authorization");
      if (header == nullptr || !sameSecret(header, expected_)) {
        reply(connection, "401 Unauthorized", "WWW-Authenticate: Bearer\r\n", "text/plain",
              "401 Unauthorized: send the client token as Authorization: Bearer TOKEN\n");
        return true;
      }
    }
    std::string body;
    try {
      body = render_();
    } catch (const std::exception& error) {
      reply(connection, "500 Internal Server Error", "", "text/plain",
            std::string("metrics: ") + error.what() + "\n");
      return true;
    }
    reply(connection, "200 OK", "", "text/plain; version=0.0.4; charset=utf-8", body);
    return true;
  }

 private:
  const std::string expected_;
  const std::function<std::string()> render_;
};

MetricsEndpoint::MetricsEndpoint(const std::string& address, std::string bearerToken,
                                 std::function<std::string()> render)
    : handler_(std::make_unique<Handler>(std::move(bearerToken), std::move(render))) {
  try {
    server_ = std::make_unique<CivetServer>(
        std::vector<std::string>{"listening_ports", address, "num_threads", "2"});
  } catch (const CivetException& error) {
    throw std::runtime_error("master: cannot serve metrics on " + address + ": " + error.what());
  }
  server_->addHandler("/metrics", handler_.get());
  const auto ports = server_->getListeningPorts();
  if (ports.empty()) throw std::runtime_error("master: cannot serve metrics on " + address);
  port_ = ports.front();
}

MetricsEndpoint::~MetricsEndpoint() {
  if (server_) server_->close();  // no handler runs once this returns
}

}  // namespace tessera::node
