// `tessera health ADDRESS`: one grpc.health.v1 check, for container HEALTHCHECKs, probes and
// scripts. Exit status 0 when the service is SERVING, 1 otherwise (down, NOT_SERVING, unknown).
#include <cstdio>
#include <memory>

#include "node/cli/commands.h"
#include "node/cli/health_check.h"

namespace tessera::node {
namespace {

struct HealthArgs {
  std::string address;
  std::string service;
  std::string tlsCa;
  double timeoutSeconds = 5;
  bool quiet = false;
};

}  // namespace

void registerHealthCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<HealthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "health", "Ask a master or worker for its grpc.health.v1 status; exit 0 when SERVING");
  cmd->add_option("address", args->address,
                  "HOST:PORT of a master, or of a worker's --health-listen")
      ->required();
  cmd->add_option("--service", args->service,
                  "Health service name (\"\": the whole server; a worker also serves "
                  "\"liveness\" and \"readiness\")");
  cmd->add_option("--tls-ca", args->tlsCa, "PEM root certificate: connect with TLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--timeout", args->timeoutSeconds, "Seconds to wait for the answer")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing; only the exit status tells");
  cmd->callback([args, &exitCode] {
    if (!(args->timeoutSeconds > 0)) throw CLI::ValidationError("--timeout", "must be > 0");
    const HealthAnswer answer =
        checkHealth(args->address, args->service, args->tlsCa,
                    std::chrono::milliseconds(static_cast<int64_t>(args->timeoutSeconds * 1000)));
    if (!args->quiet) {
      if (answer.detail.empty())
        std::printf("%s\n", healthStatusName(answer.status));
      else
        std::printf("%s: %s\n", healthStatusName(answer.status), answer.detail.c_str());
    }
    exitCode = answer.status == HealthStatus::Serving ? 0 : 1;
  });
}

}  // namespace tessera::node
