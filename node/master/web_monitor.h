#pragma once
// The web monitor: HTML pages of jobs, one job (per-frame progress, the latest preview of each
// frame, task errors) and workers, served by the master over plain HTTP (civetweb) on its own
// port, with no outside assets. Everything needs the client token: a person signs in with it
// once (a session cookie), a script may send it as Authorization: Bearer. Actions (pause,
// resume, cancel, retry, requeue a frame) are POSTs only; from a browser session each must carry
// the session's CSRF token and come from the monitor's own origin (Origin, else Referer).
#include <memory>
#include <string>

#include "node/master/monitor_sessions.h"

class CivetServer;

namespace tessera::node {

class MasterCore;

class WebMonitor {
 public:
  // Listens on `address` (HOST:PORT; port 0 picks a free one). Throws std::runtime_error when
  // it cannot be bound.
  WebMonitor(MasterCore& core, const std::string& address, std::string clientToken);
  // Returns once no request is being answered.
  ~WebMonitor();
  WebMonitor(const WebMonitor&) = delete;
  WebMonitor& operator=(const WebMonitor&) = delete;

  int port() const { return port_; }

 private:
  class Handler;

  std::unique_ptr<Handler> handler_;
  std::unique_ptr<CivetServer> server_;
  int port_ = 0;
};

}  // namespace tessera::node
