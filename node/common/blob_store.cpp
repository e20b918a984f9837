#include "node/common/blob_store.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "node/common/content_hash.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {

std::string BlobStore::addBytes(std::string bytes) {
  std::string hash = contentHash(bytes);
  auto held = std::make_shared<const std::string>(std::move(bytes));
  std::lock_guard lock(mutex_);
  bytes_.emplace(hash, std::move(held));
  ++references_[hash];
  return hash;
}

void BlobStore::release(const std::string& hash) {
  std::lock_guard lock(mutex_);
  auto it = references_.find(hash);
  if (it == references_.end()) return;
  if (--it->second > 0) return;
  references_.erase(it);
  bytes_.erase(hash);
  files_.erase(hash);
}

size_t BlobStore::size() const {
  std::lock_guard lock(mutex_);
  return bytes_.size() + files_.size();
}

void BlobStore::addFile(const std::string& contentHash, const std::filesystem::path& root,
                        const std::string& relative) {
  std::lock_guard lock(mutex_);
  files_[contentHash] = {root, relative};
  ++references_[contentHash];
}

BlobStore::Streamed BlobStore::stream(
    const std::string& hash, size_t pieceBytes,
    const std::function<bool(std::string_view, uint64_t)>& send) const {
  pieceBytes = std::max<size_t>(pieceBytes, 1);
  FileBlob file;
  std::shared_ptr<const std::string> held;
  {
    std::lock_guard lock(mutex_);
    if (auto it = bytes_.find(hash); it != bytes_.end()) {
      held = it->second;
    } else if (auto found = files_.find(hash); found != files_.end()) {
      file = found->second;
    } else {
      return Streamed::Unknown;
    }
  }
  if (held) {
    const std::string_view bytes(*held);
    size_t offset = 0;
    do {
      const std::string_view piece = bytes.substr(offset, pieceBytes);
      if (!send(piece, bytes.size())) return Streamed::Stopped;
      offset += piece.size();
    } while (offset < bytes.size());
    return Streamed::Sent;
  }
  ConfinedFile opened;
  try {
    opened = openConfined(file.root, file.relative, "asset");
  } catch (const ConfinedPathError& refused) {
    spdlog::warn("blob {}: {}", hash, refused.what());
    return Streamed::Refused;
  }
  ContentHasher hasher;
  std::string piece(std::min<uint64_t>(pieceBytes, std::max<uint64_t>(opened.size, 1)), '\0');
  bool first = true;
  while (true) {
    const ssize_t n = ::read(opened.fd.get(), piece.data(), piece.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      spdlog::warn("blob {}: reading {}: {}", hash, opened.path.string(), std::strerror(errno));
      return first ? Streamed::Refused : Streamed::Changed;
    }
    if (n == 0 && !first) break;
    const std::string_view data(piece.data(), static_cast<size_t>(n));
    hasher.update(data);
    if (!send(data, opened.size)) return Streamed::Stopped;
    first = false;
    if (n == 0) break;  // an empty file is one empty piece
  }
  // A file edited since submission is not the blob the job was planned with.
  if (hasher.finish() != hash) {
    spdlog::warn("blob {}: {} changed since the job was submitted", hash, opened.path.string());
    return Streamed::Changed;
  }
  return Streamed::Sent;
}

std::optional<std::string> BlobStore::read(const std::string& hash) const {
  std::string bytes;
  const Streamed result = stream(hash, 1 << 20, [&](std::string_view piece, uint64_t total) {
    if (bytes.empty()) bytes.reserve(total);
    bytes.append(piece);
    return true;
  });
  if (result != Streamed::Sent) return std::nullopt;
  return bytes;
}

}  // namespace tessera::node
