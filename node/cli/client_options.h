#pragma once
// The options every client verb takes (--master, --token, --tls-ca, --timeout) and the client
// they make.
#include <CLI/CLI.hpp>
#include <string>

#include "node/cli/farm_client.h"

namespace tessera::node {

struct ClientArgs {
  std::string master = "127.0.0.1:7070";
  std::string token;
  std::string tlsCa;
  double timeoutSeconds = 30;
};

void addClientOptions(CLI::App* cmd, ClientArgs& args);
FarmClient makeClient(const ClientArgs& args);

}  // namespace tessera::node
