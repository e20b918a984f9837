#pragma once
// One unary call with raw request bytes through a generic stub, waited for: for calls whose
// generated code is not at hand (grpc.health.v1, or deliberately malformed requests in tests).
// gRPC's GenericStub offers only the callback form, so the wait lives here, once.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <optional>
#include <string>

namespace tessera::node {

struct GenericReply {
  grpc::Status status;
  std::optional<std::string>
      bytes;  // the response; nullopt when the call failed or it was unreadable
};

// `context` carries the caller's deadline and metadata.
GenericReply genericUnaryCall(grpc::GenericStub& stub, grpc::ClientContext& context,
                              const std::string& method, const std::string& requestBytes);

}  // namespace tessera::node
