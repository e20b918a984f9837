// JobService's frames-out calls: the list of a job's finished files and their chunked stream.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "node/common/call_auth.h"
#include "node/master/job_service.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

// A job's record and the frame files it has finished, which are all a client may list or fetch.
std::pair<scheduler::JobRecord, std::vector<std::string>> finishedOutputs(
    MasterCore& core, const std::string& jobId) {
  const auto status = core.scheduler().status(jobId);
  return {core.scheduler().job(jobId), {status.outputs().begin(), status.outputs().end()}};
}

}  // namespace

grpc::Status JobService::ListOutputs(grpc::ServerContext* context,
                                     const v1::ListOutputsRequest* request,
                                     v1::ListOutputsResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    const auto [job, outputs] = finishedOutputs(core_, request->job_id());
    for (auto& file : core_.outputs().list(job, outputs)) *response->add_files() = std::move(file);
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, fmt::format("job_id: {}", missing.what())};
  } catch (const std::exception& error) {
    return {grpc::StatusCode::INTERNAL, error.what()};
  }
}

grpc::Status JobService::FetchOutput(grpc::ServerContext* context,
                                     const v1::FetchOutputRequest* request,
                                     grpc::ServerWriter<v1::FetchOutputResponse>* writer) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  try {
    const auto [job, outputs] = finishedOutputs(core_, request->job_id());
    v1::FetchOutputResponse message;
    core_.outputs().stream(job, outputs, request->path(), request->offset(),
                           core_.options().limits.maxChunkBytes,
                           [&](std::string_view piece, uint64_t total) {
                             message.set_total_bytes(total);
                             message.set_chunk(std::string(piece));
                             if (!writer->Write(message)) return false;
                             core_.metrics().outputBytesFetched(piece.size());
                             return true;
                           });
    return grpc::Status::OK;
  } catch (const scheduler::JobNotFound& missing) {
    return {grpc::StatusCode::NOT_FOUND, fmt::format("job_id: {}", missing.what())};
  } catch (const NotAnOutput& refused) {
    return {grpc::StatusCode::INVALID_ARGUMENT, refused.what()};
  } catch (const ConfinedPathError& gone) {
    return {grpc::StatusCode::NOT_FOUND, gone.what()};
  } catch (const std::exception& error) {
    return {grpc::StatusCode::INTERNAL, error.what()};
  }
}

}  // namespace tessera::node
