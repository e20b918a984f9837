#include "node/common/blob_store.h"

#include <spdlog/spdlog.h>

#include "node/common/content_hash.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {

std::string BlobStore::addBytes(std::string bytes) {
  std::string hash = contentHash(bytes);
  std::lock_guard lock(mutex_);
  bytes_.emplace(hash, std::move(bytes));
  return hash;
}

void BlobStore::addFile(const std::string& contentHash, const std::filesystem::path& root,
                        const std::string& relative) {
  std::lock_guard lock(mutex_);
  files_[contentHash] = {root, relative};
}

std::optional<std::string> BlobStore::read(const std::string& hash) const {
  FileBlob file;
  {
    std::lock_guard lock(mutex_);
    if (auto it = bytes_.find(hash); it != bytes_.end()) return it->second;
    auto it = files_.find(hash);
    if (it == files_.end()) return std::nullopt;
    file = it->second;
  }
  std::string bytes;
  try {
    bytes = readConfined(file.root, file.relative, "asset");
  } catch (const ConfinedPathError& refused) {
    spdlog::warn("blob {}: {}", hash, refused.what());
    return std::nullopt;
  }
  // A file edited since submission is not the blob the job was planned with.
  if (contentHash(bytes) != hash) return std::nullopt;
  return bytes;
}

}  // namespace tessera::node
