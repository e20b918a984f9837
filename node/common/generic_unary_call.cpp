#include "node/common/generic_unary_call.h"

#include <condition_variable>
#include <mutex>
#include <vector>

namespace tessera::node {

GenericReply genericUnaryCall(grpc::GenericStub& stub, grpc::ClientContext& context,
                              const std::string& method, const std::string& requestBytes) {
  grpc::Slice slice(requestBytes);
  grpc::ByteBuffer request(&slice, 1), response;
  std::mutex mutex;
  std::condition_variable done;
  bool finished = false;
  GenericReply reply;
  stub.UnaryCall(&context, method, grpc::StubOptions(), &request, &response,
                 [&](grpc::Status result) {
                   std::lock_guard lock(mutex);
                   reply.status = std::move(result);
                   finished = true;
                   done.notify_all();
                 });
  {
    std::unique_lock lock(mutex);
    done.wait(lock, [&] { return finished; });
  }
  if (!reply.status.ok()) return reply;
  std::vector<grpc::Slice> slices;
  if (!response.Dump(&slices).ok()) return reply;
  std::string bytes;
  for (const auto& part : slices)
    bytes.append(reinterpret_cast<const char*>(part.begin()), part.size());
  reply.bytes = std::move(bytes);
  return reply;
}

}  // namespace tessera::node
