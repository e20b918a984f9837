#pragma once
// Tokens in call metadata: `authorization: Bearer <token>`. Clients and workers have separate
// tokens, so a leaked worker token cannot submit or cancel jobs.
#include <grpcpp/grpcpp.h>

#include <string>

namespace tessera::node {

inline constexpr const char* kAuthorizationKey = "authorization";

// OK when the call carries `token`; UNAUTHENTICATED (and nothing else happens) otherwise.
grpc::Status authorizeCall(const grpc::ServerContext& context, const std::string& token,
                           const char* role);

// Adds the token to an outgoing call.
void addCallToken(grpc::ClientContext& context, const std::string& token);

}  // namespace tessera::node
