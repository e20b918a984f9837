#pragma once
// A request gRPC cannot decode into its message (bad wire format, or a string field that is not
// valid UTF-8) never reaches a handler: gRPC answers INTERNAL with an empty message. This
// interceptor turns that answer into INVALID_ARGUMENT naming the method, so the caller knows the
// fault is in what it sent. Handlers never answer INTERNAL without a message.
#include <grpcpp/support/server_interceptor.h>

namespace tessera::node {

class UndecodableRequestInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace tessera::node
