#pragma once
// A grpc.health.v1.Health/Check client. The health proto's generated code is not shipped by
// Debian's gRPC, so the two tiny messages are encoded by hand and sent through a generic stub.
#include <chrono>
#include <filesystem>
#include <string>

namespace tessera::node {

enum class HealthStatus { Unknown, Serving, NotServing, ServiceUnknown, Unreachable };

struct HealthAnswer {
  HealthStatus status = HealthStatus::Unreachable;
  std::string detail;  // the gRPC error when the call itself failed
};

// Asks `address` (HOST:PORT) for the status of `service` ("" is the whole server). An
// empty `rootCertificate` means plaintext. Never throws for network errors: they are
// reported as Unreachable (or ServiceUnknown for a name the server does not know).
HealthAnswer checkHealth(const std::string& address, const std::string& service,
                         const std::filesystem::path& rootCertificate,
                         std::chrono::milliseconds timeout);

const char* healthStatusName(HealthStatus status);

}  // namespace tessera::node
