// JobService's assets-in calls: which of a scene's files the master lacks, and their chunked
// upload into the master's content-addressed asset store.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "node/common/call_auth.h"
#include "node/master/job_service.h"

namespace tessera::node {
namespace {

// Hashes in one FindMissingAssets request.
constexpr int kMaxHashesPerRequest = 10000;

grpc::Status refusal(const UploadRefused& refused) {
  return {refused.why == UploadRefused::Why::TooLarge ? grpc::StatusCode::RESOURCE_EXHAUSTED
                                                      : grpc::StatusCode::INVALID_ARGUMENT,
          refused.what()};
}

}  // namespace

grpc::Status JobService::FindMissingAssets(grpc::ServerContext* context,
                                           const v1::FindMissingAssetsRequest* request,
                                           v1::FindMissingAssetsResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  if (request->content_hashes_size() > kMaxHashesPerRequest)
    return {grpc::StatusCode::INVALID_ARGUMENT,
            fmt::format("content_hashes: {} in one request, at most {}",
                        request->content_hashes_size(), kMaxHashesPerRequest)};
  try {
    const std::vector<std::string> hashes(request->content_hashes().begin(),
                                          request->content_hashes().end());
    for (auto& hash : core_.assetStore().missing(hashes)) response->add_missing(std::move(hash));
    return grpc::Status::OK;
  } catch (const UploadRefused& refused) {
    return refusal(refused);
  }
}

grpc::Status JobService::UploadAsset(grpc::ServerContext* context,
                                     grpc::ServerReader<v1::UploadAssetRequest>* reader,
                                     v1::UploadAssetResponse* response) {
  if (auto status = authorizeCall(*context, core_.options().clientToken, "client"); !status.ok())
    return status;
  v1::UploadAssetRequest message;
  if (!reader->Read(&message))
    return {grpc::StatusCode::INVALID_ARGUMENT, "content_hash: an upload needs a first message"};
  const uint32_t maxChunk = core_.options().limits.maxChunkBytes;
  const std::string hash = message.content_hash();
  try {
    AssetStore::Upload upload(core_.assetStore(), hash, message.total_bytes());
    do {
      if (message.chunk().size() > maxChunk)
        return {grpc::StatusCode::INVALID_ARGUMENT,
                fmt::format("chunk: {} bytes, over the master's limit of {} per message",
                            message.chunk().size(), maxChunk)};
      upload.write(message.chunk());
      core_.metrics().assetBytesUploaded(message.chunk().size());
    } while (reader->Read(&message));
    upload.finish();
    response->set_content_hash(hash);
  } catch (const UploadRefused& refused) {
    return refusal(refused);
  } catch (const std::exception& error) {
    spdlog::error("asset upload: {}", error.what());
    return {grpc::StatusCode::INTERNAL, fmt::format("master: {}", error.what())};
  }
  return grpc::Status::OK;
}

}  // namespace tessera::node
