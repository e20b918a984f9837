#pragma once
// Tokens in call metadata: `authorization: Bearer <token>`. Clients and workers have separate
// tokens, so a leaked worker token cannot submit or cancel jobs.
#include <grpcpp/grpcpp.h>

#include <string>

namespace tessera::node {

inline constexpr const char* kAuthorizationKey = "authorization";
// A registered worker's id and session key (node/master/worker_sessions.h), on every worker call
// after RegisterWorker.
inline constexpr const char* kWorkerIdKey = "tessera-worker-id";
inline constexpr const char* kWorkerSessionKey = "tessera-worker-session";

// OK when the call carries `token`; UNAUTHENTICATED (and nothing else happens) otherwise.
grpc::Status authorizeCall(const grpc::ServerContext& context, const std::string& token,
                           const char* role);

// Adds the token to an outgoing call.
void addCallToken(grpc::ClientContext& context, const std::string& token);

// Adds a worker's session to an outgoing call.
void addWorkerSession(grpc::ClientContext& context, const std::string& workerId,
                      const std::string& sessionKey);

}  // namespace tessera::node
