#include "node/cli/health_check.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>

#include "node/common/credentials.h"
#include "node/common/generic_unary_call.h"

namespace tessera::node {
namespace {

// HealthCheckRequest { string service = 1; }
std::string encodeRequest(const std::string& service) {
  std::string bytes;
  if (service.empty()) return bytes;
  bytes.push_back(static_cast<char>((1 << 3) | 2));  // field 1, length-delimited
  uint64_t length = service.size();
  while (length >= 0x80) {
    bytes.push_back(static_cast<char>((length & 0x7f) | 0x80));
    length >>= 7;
  }
  bytes.push_back(static_cast<char>(length));
  return bytes + service;
}

// HealthCheckResponse { ServingStatus status = 1; }: UNKNOWN 0, SERVING 1, NOT_SERVING 2,
// SERVICE_UNKNOWN 3. Unknown fields are skipped, as protobuf requires.
HealthStatus decodeResponse(const std::string& bytes) {
  google::protobuf::io::CodedInputStream input(reinterpret_cast<const uint8_t*>(bytes.data()),
                                               static_cast<int>(bytes.size()));
  uint32_t value = 0;
  while (const uint32_t tag = input.ReadTag()) {
    if (tag == ((1 << 3) | 0)) {
      if (!input.ReadVarint32(&value)) return HealthStatus::Unknown;
    } else if (!google::protobuf::internal::WireFormatLite::SkipField(&input, tag)) {
      return HealthStatus::Unknown;
    }
  }
  switch (value) {
    case 1:
      return HealthStatus::Serving;
    case 2:
      return HealthStatus::NotServing;
    case 3:
      return HealthStatus::ServiceUnknown;
    default:
      return HealthStatus::Unknown;
  }
}

}  // namespace

HealthAnswer checkHealth(const std::string& address, const std::string& service,
                         const std::filesystem::path& rootCertificate,
                         std::chrono::milliseconds timeout) {
  auto channel = grpc::CreateChannel(address, channelCredentials(rootCertificate));
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  const GenericReply reply =
      genericUnaryCall(stub, context, "/grpc.health.v1.Health/Check", encodeRequest(service));
  const grpc::Status& status = reply.status;
  if (status.error_code() == grpc::StatusCode::NOT_FOUND)
    return {HealthStatus::ServiceUnknown, status.error_message()};
  if (!status.ok())
    return {HealthStatus::Unreachable,
            status.error_message().empty()
                ? "gRPC status " + std::to_string(static_cast<int>(status.error_code()))
                : status.error_message()};
  if (!reply.bytes) return {HealthStatus::Unknown, "undecodable response"};
  return {decodeResponse(*reply.bytes), ""};
}

const char* healthStatusName(HealthStatus status) {
  switch (status) {
    case HealthStatus::Serving:
      return "SERVING";
    case HealthStatus::NotServing:
      return "NOT_SERVING";
    case HealthStatus::ServiceUnknown:
      return "SERVICE_UNKNOWN";
    case HealthStatus::Unreachable:
      return "UNREACHABLE";
    case HealthStatus::Unknown:
      break;
  }
  return "UNKNOWN";
}

}  // namespace tessera::node
