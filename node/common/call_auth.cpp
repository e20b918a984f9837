#include "node/common/call_auth.h"

namespace tessera::node {
namespace {

// Compares without an early exit, so timing does not reveal how much of a token matched.
bool sameToken(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char difference = 0;
  for (size_t i = 0; i < a.size(); ++i) difference |= static_cast<unsigned char>(a[i] ^ b[i]);
  return difference == 0;
}

}  // namespace

grpc::Status authorizeCall(const grpc::ServerContext& context, const std::string& token,
                           const char* role) {
  const auto& metadata = context.client_metadata();
  auto it = metadata.find(kAuthorizationKey);
  if (it == metadata.end())
    return {grpc::StatusCode::UNAUTHENTICATED,
            std::string("missing 'authorization: Bearer <token>' metadata (") + role + " token)"};
  const std::string_view value(it->second.data(), it->second.size());
  constexpr std::string_view kBearer = "Bearer ";
  if (value.substr(0, kBearer.size()) != kBearer || !sameToken(value.substr(kBearer.size()), token))
    return {grpc::StatusCode::UNAUTHENTICATED, std::string("wrong ") + role + " token"};
  return grpc::Status::OK;
}

void addCallToken(grpc::ClientContext& context, const std::string& token) {
  context.AddMetadata(kAuthorizationKey, "Bearer " + token);
}

void addWorkerSession(grpc::ClientContext& context, const std::string& workerId,
                      const std::string& sessionKey) {
  context.AddMetadata(kWorkerIdKey, workerId);
  context.AddMetadata(kWorkerSessionKey, sessionKey);
}

}  // namespace tessera::node
