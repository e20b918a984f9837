#include "node/common/blob_store.h"

#include <fstream>
#include <iterator>

#include "node/common/content_hash.h"

namespace tessera::node {

std::string BlobStore::addBytes(std::string bytes) {
  std::string hash = contentHash(bytes);
  std::lock_guard lock(mutex_);
  bytes_.emplace(hash, std::move(bytes));
  return hash;
}

void BlobStore::addFile(const std::string& contentHash, const std::filesystem::path& file) {
  std::lock_guard lock(mutex_);
  files_[contentHash] = file;
}

std::optional<std::string> BlobStore::read(const std::string& hash) const {
  std::filesystem::path file;
  {
    std::lock_guard lock(mutex_);
    if (auto it = bytes_.find(hash); it != bytes_.end()) return it->second;
    auto it = files_.find(hash);
    if (it == files_.end()) return std::nullopt;
    file = it->second;
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) return std::nullopt;
  std::string bytes(std::istreambuf_iterator<char>(stream), {});
  // A file edited since submission is not the blob the job was planned with.
  if (contentHash(bytes) != hash) return std::nullopt;
  return bytes;
}

}  // namespace tessera::node
