// Fuzz target: every farm request message, as raw bytes, handed to the master's services over
// loopback gRPC, with and without valid credentials. The first input byte picks the RPC, the
// second the credentials; the rest is one message (several for a client stream such as
// UploadResult or UploadAsset, split at "\0MSG").
// The master must answer every call with a status that says what was wrong: an undecodable
// request is INVALID_ARGUMENT, never INTERNAL without a message, and a handler never throws
// (UNKNOWN). Either aborts the run as a finding.
#include <google/protobuf/descriptor.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "node/common/call_auth.h"
#include "node/master/master_server.h"
#include "tessera/v1/farm.grpc.pb.h"

namespace {

using namespace tessera;

// Every RPC of both services. The first twelve keep the order the seeds' first byte was written
// for; RPCs added since follow in the proto's order, so a new RPC is fuzzed without an edit here.
const std::vector<std::string>& methods() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> names = {
        "/tessera.v1.JobService/SubmitJob",     "/tessera.v1.JobService/GetJob",
        "/tessera.v1.JobService/ListJobs",      "/tessera.v1.JobService/CancelJob",
        "/tessera.v1.JobService/WatchJob",      "/tessera.v1.TaskService/RegisterWorker",
        "/tessera.v1.TaskService/LeaseTask",    "/tessera.v1.TaskService/Heartbeat",
        "/tessera.v1.TaskService/UploadResult", "/tessera.v1.TaskService/FailTask",
        "/tessera.v1.TaskService/GetAsset",     "/tessera.v1.JobService/RetryJob",
    };
    for (const std::string service : {"JobService", "TaskService"}) {
      const auto* descriptor = v1::JobSpec::descriptor()->file()->FindServiceByName(service);
      if (!descriptor) std::abort();
      for (int i = 0; i < descriptor->method_count(); ++i) {
        const std::string name = "/tessera.v1." + service + "/" + descriptor->method(i)->name();
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
      }
    }
    return names;
  }();
  return all;
}

// Whether METHOD ("/tessera.v1.Service/Name") takes a stream of requests.
bool clientStreaming(const std::string& method) {
  std::string fullName = method.substr(1);
  fullName[fullName.find('/')] = '.';
  const auto* descriptor =
      google::protobuf::DescriptorPool::generated_pool()->FindMethodByName(fullName);
  if (!descriptor) std::abort();
  return descriptor->client_streaming();
}

struct Farm {
  std::filesystem::path root;
  std::unique_ptr<node::MasterServer> master;
  std::shared_ptr<grpc::Channel> channel;
  std::string workerId, sessionKey;

  Farm() {
    spdlog::set_level(spdlog::level::off);  // millions of refusals are not worth logging
    root = std::filesystem::temp_directory_path() /
           ("tessera-fuzz-farm-" + std::to_string(::getpid()));
    std::filesystem::remove_all(root);
    node::MasterOptions options;
    options.listenAddress = "127.0.0.1:0";
    options.dataDirectory = root / "data";
    options.outputRoot = root / "out";
    options.assetRoot = root / "assets";
    std::filesystem::create_directories(options.assetRoot);
    options.clientToken = "client";
    options.workerToken = "worker";
    // Small jobs only: fuzzed submissions accumulate over a run.
    options.limits.render.maxWidth = 256;
    options.limits.render.maxHeight = 256;
    options.limits.render.maxTilesPerJob = 64;
    options.limits.render.maxFrames = 4;
    master = std::make_unique<node::MasterServer>(options);
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(master->port()),
                                  grpc::InsecureChannelCredentials());
    auto workers = v1::TaskService::NewStub(channel);
    grpc::ClientContext context;
    node::addCallToken(context, "worker");
    v1::RegisterWorkerRequest request;
    v1::RegisterWorkerResponse response;
    if (!workers->RegisterWorker(&context, request, &response).ok()) std::abort();
    workerId = response.worker_id();
    sessionKey = response.session_key();
  }
  ~Farm() {
    master.reset();
    std::filesystem::remove_all(root);
  }
};

Farm& farm() {
  static Farm instance;
  return instance;
}

bool await(grpc::CompletionQueue& queue) {
  void* tag = nullptr;
  bool ok = false;
  return queue.Next(&tag, &ok) && ok;
}

grpc::ByteBuffer buffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

grpc::Status call(const char* method, uint8_t credentials,
                  const std::vector<std::string>& messages) {
  Farm& f = farm();
  grpc::GenericStub stub(f.channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(300));
  const bool jobs = std::string(method).find("JobService") != std::string::npos;
  switch (credentials % 4) {
    case 0:  // the right token (and, for workers, the session)
      node::addCallToken(context, jobs ? "client" : "worker");
      if (!jobs) node::addWorkerSession(context, f.workerId, f.sessionKey);
      break;
    case 1:  // the other role's token
      node::addCallToken(context, jobs ? "worker" : "client");
      break;
    case 2:  // the worker token, a session that is not valid
      node::addCallToken(context, "worker");
      node::addWorkerSession(context, f.workerId, "0");
      break;
    default:  // nothing
      break;
  }
  grpc::CompletionQueue queue;
  auto stream = stub.PrepareCall(&context, method, &queue);
  stream->StartCall(nullptr);
  bool open = await(queue);
  for (const auto& message : messages) {
    if (!open) break;
    stream->Write(buffer(message), nullptr);
    open = await(queue);
  }
  if (open) {
    stream->WritesDone(nullptr);
    open = await(queue);
  }
  for (int reads = 0; reads < 64; ++reads) {
    grpc::ByteBuffer response;
    stream->Read(&response, nullptr);
    if (!await(queue)) break;
  }
  grpc::Status status;
  stream->Finish(&status, nullptr);
  await(queue);
  queue.Shutdown();
  void* tag;
  bool ok;
  while (queue.Next(&tag, &ok)) {
  }
  return status;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const char* method = methods()[data[0] % methods().size()].c_str();
  const std::string rest(reinterpret_cast<const char*>(data) + 2, size - 2);
  std::vector<std::string> messages;
  const std::string separator("\0MSG", 4);
  size_t start = 0;
  while (true) {
    const size_t end = rest.find(separator, start);
    messages.push_back(
        rest.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos || messages.size() >= 16) break;
    start = end + separator.size();
  }
  // Only a client stream takes several messages; a unary or server-streaming call takes one.
  if (!clientStreaming(method)) messages.resize(1);
  const grpc::Status status = call(method, data[1], messages);
  const bool silentInternal =
      status.error_code() == grpc::StatusCode::INTERNAL && status.error_message().empty();
  if (silentInternal || status.error_code() == grpc::StatusCode::UNKNOWN) {
    std::fprintf(stderr, "%s answered %d with '%s'\n", method,
                 static_cast<int>(status.error_code()), status.error_message().c_str());
    std::abort();
  }
  return 0;
}
