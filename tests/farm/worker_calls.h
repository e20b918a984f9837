#pragma once
// Raw TaskService calls with chosen credentials (token, worker id, session key), for the
// identity and authorization tests.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <optional>
#include <string>

#include "farm_fixture.h"
#include "node/common/call_auth.h"
#include "renderer/image_io/exr_memory.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace tessera::node::testing {

// Who a call claims to be: its bearer token (none: no authorization metadata at all) and the
// worker session it sends (empty id: none).
struct Caller {
  std::optional<std::string> token;
  std::string workerId;
  std::string sessionKey;
};

inline void prepare(grpc::ClientContext& context, const Caller& caller) {
  if (caller.token) addCallToken(context, *caller.token);
  if (!caller.workerId.empty()) addWorkerSession(context, caller.workerId, caller.sessionKey);
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
}

class WorkerCalls {
 public:
  explicit WorkerCalls(const std::string& address)
      : stub_(v1::TaskService::NewStub(
            grpc::CreateChannel(address, grpc::InsecureChannelCredentials()))) {}

  grpc::Status registerWorker(const Caller& caller, v1::RegisterWorkerResponse* response) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::RegisterWorkerRequest request;
    request.set_hostname("test");
    return stub_->RegisterWorker(&context, request, response);
  }
  // A newly registered worker's credentials.
  Caller registered(const std::string& token) {
    v1::RegisterWorkerResponse response;
    const grpc::Status status = registerWorker({token, "", ""}, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return {token, response.worker_id(), response.session_key()};
  }

  grpc::Status lease(const Caller& caller, const std::string& workerId,
                     v1::LeaseTaskResponse* response, uint32_t waitMs = 2000) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::LeaseTaskRequest request;
    request.set_worker_id(workerId);
    request.set_wait_ms(waitMs);
    return stub_->LeaseTask(&context, request, response);
  }
  grpc::Status heartbeat(const Caller& caller, const std::string& workerId,
                         const std::string& leaseId, v1::HeartbeatResponse* response) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::HeartbeatRequest request;
    request.set_worker_id(workerId);
    request.add_lease_ids(leaseId);
    return stub_->Heartbeat(&context, request, response);
  }
  grpc::Status upload(const Caller& caller, const std::string& leaseId, const std::string& bytes) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::UploadResultResponse response;
    auto writer = stub_->UploadResult(&context, &response);
    v1::UploadResultRequest message;
    message.set_lease_id(leaseId);
    message.set_total_bytes(bytes.size());
    constexpr size_t kChunk = 4096;
    for (size_t offset = 0; offset < bytes.size(); offset += kChunk) {
      message.set_chunk(bytes.substr(offset, kChunk));
      if (!writer->Write(message)) break;
      message.Clear();
    }
    writer->WritesDone();
    return writer->Finish();
  }
  grpc::Status fail(const Caller& caller, const std::string& workerId, const std::string& leaseId) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::FailTaskRequest request;
    request.set_worker_id(workerId);
    request.set_lease_id(leaseId);
    request.set_error("test failure");
    v1::FailTaskResponse response;
    return stub_->FailTask(&context, request, &response);
  }
  grpc::Status getAsset(const Caller& caller, const std::string& workerId,
                        const std::string& contentHash, std::string* bytes = nullptr) {
    grpc::ClientContext context;
    prepare(context, caller);
    v1::GetAssetRequest request;
    request.set_worker_id(workerId);
    request.set_content_hash(contentHash);
    auto reader = stub_->GetAsset(&context, request);
    v1::GetAssetResponse message;
    while (reader->Read(&message))
      if (bytes) *bytes += message.chunk();
    return reader->Finish();
  }

 private:
  std::unique_ptr<v1::TaskService::Stub> stub_;
};

// A correct tile of the pattern (RGBA, as smallScene renders), as a worker would upload it.
inline std::string patternTileExr(const v1::TaskAssignment& task) {
  ImageBuffer tile(task.x1() - task.x0(), task.y1() - task.y0(), {"R", "G", "B", "A"});
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x)
      for (size_t c = 0; c < tile.channelCount(); ++c)
        tile.at(x, y, c) = patternValue(task.frame(), task.x0() + x, task.y0() + y, c);
  return encodeExr(tile, {task.x0(), task.y0()}).bytes;
}

}  // namespace tessera::node::testing
