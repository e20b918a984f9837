#include "node/cli/client_options.h"

#include <chrono>

namespace tessera::node {

void addClientOptions(CLI::App* cmd, ClientArgs& args) {
  cmd->add_option("--master", args.master, "Master HOST:PORT")->capture_default_str();
  cmd->add_option("--token", args.token, "Client token")
      ->envname("TESSERA_CLIENT_TOKEN")
      ->required();
  cmd->add_option("--tls-ca", args.tlsCa, "PEM root certificate: connect with TLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--timeout", args.timeoutSeconds,
                  "Seconds a call (or a silent watch) may take before it fails")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
}

FarmClient makeClient(const ClientArgs& args) {
  FarmClient client(args.master, args.token, args.tlsCa);
  client.setCallTimeout(
      std::chrono::milliseconds(static_cast<int64_t>(args.timeoutSeconds * 1000)));
  return client;
}

}  // namespace tessera::node
