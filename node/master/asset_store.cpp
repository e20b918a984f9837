#include "node/master/asset_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>

#include "node/common/content_hash.h"
#include "scheduler/secure_random.h"

namespace tessera::node {
namespace {

bool isContentHash(const std::string& hash) {
  if (hash.size() != 64) return false;
  for (char c : hash)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

void requireContentHash(const std::string& hash, const std::string& field) {
  if (!isContentHash(hash))
    throw UploadRefused(UploadRefused::Why::Invalid,
                        fmt::format("{}: '{}' is not a SHA-256 in 64 lower-case hex digits", field,
                                    hash.substr(0, 80)));
}

std::string systemError(const std::string& what, const std::filesystem::path& path) {
  return fmt::format("{} {}: {}", what, path.string(), std::strerror(errno));
}

}  // namespace

struct AssetStore::Upload::Hasher {
  ContentHasher hasher;
};

AssetStore::AssetStore(std::filesystem::path directory, uint64_t maxFileBytes,
                       uint64_t maxTotalBytes)
    : directory_(std::move(directory)), maxFileBytes_(maxFileBytes), maxTotalBytes_(maxTotalBytes) {
  // The directory is made with the first upload: a master that is never sent files (a local
  // farm) has none to remove.
  std::error_code absent;
  if (!std::filesystem::is_directory(directory_, absent)) return;
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("tmp-", 0) == 0) {
      std::filesystem::remove(entry.path());  // an upload a crash interrupted
      continue;
    }
    if (entry.is_regular_file()) storedBytes_ += entry.file_size();
  }
}

std::filesystem::path AssetStore::blobPath(const std::string& contentHash) const {
  return directory_ / contentHash;
}

bool AssetStore::has(const std::string& contentHash) const {
  std::error_code error;
  return isContentHash(contentHash) &&
         std::filesystem::is_regular_file(blobPath(contentHash), error);
}

std::vector<std::string> AssetStore::missing(const std::vector<std::string>& hashes) const {
  std::vector<std::string> absent;
  std::set<std::string> seen;
  for (size_t i = 0; i < hashes.size(); ++i) {
    requireContentHash(hashes[i], fmt::format("content_hashes[{}]", i));
    if (seen.insert(hashes[i]).second && !has(hashes[i])) absent.push_back(hashes[i]);
  }
  return absent;
}

uint64_t AssetStore::storedBytes() const {
  std::lock_guard lock(mutex_);
  return storedBytes_;
}

AssetStore::Upload::Upload(AssetStore& store, std::string contentHash, uint64_t totalBytes)
    : store_(store),
      hash_(std::move(contentHash)),
      total_(totalBytes),
      hasher_(std::make_unique<Hasher>()) {
  requireContentHash(hash_, "content_hash");
  if (total_ > store_.maxFileBytes_)
    throw UploadRefused(UploadRefused::Why::TooLarge,
                        fmt::format("total_bytes: {} is over the master's limit of {} bytes per "
                                    "asset",
                                    total_, store_.maxFileBytes_));
  {
    std::lock_guard lock(store_.mutex_);
    if (store_.storedBytes_ + store_.reservedBytes_ + total_ > store_.maxTotalBytes_)
      throw UploadRefused(UploadRefused::Why::TooLarge,
                          fmt::format("total_bytes: {} more would take the master's asset store "
                                      "over its limit of {} bytes ({} stored)",
                                      total_, store_.maxTotalBytes_, store_.storedBytes_));
    store_.reservedBytes_ += total_;
  }
  temporary_ =
      store_.directory_ / ("tmp-" + hash_.substr(0, 16) + "-" + scheduler::secureRandomHex(8));
  std::error_code error;
  std::filesystem::create_directories(store_.directory_, error);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    std::lock_guard lock(store_.mutex_);
    store_.reservedBytes_ -= total_;
    throw std::runtime_error(systemError("cannot create", temporary_));
  }
}

AssetStore::Upload::~Upload() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_) ::unlink(temporary_.c_str());
  std::lock_guard lock(store_.mutex_);
  store_.reservedBytes_ -= total_;
}

void AssetStore::Upload::write(std::string_view bytes) {
  if (received_ + bytes.size() > total_)
    throw UploadRefused(
        UploadRefused::Why::Invalid,
        fmt::format("chunk: more bytes than the {} announced in total_bytes", total_));
  hasher_->hasher.update(bytes);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(systemError("cannot write", temporary_));
    bytes.remove_prefix(static_cast<size_t>(n));
    received_ += static_cast<uint64_t>(n);
  }
}

void AssetStore::Upload::finish() {
  if (received_ != total_)
    throw UploadRefused(
        UploadRefused::Why::Invalid,
        fmt::format("chunk: {} bytes arrived, total_bytes announced {}", received_, total_));
  const std::string hash = hasher_->hasher.finish();
  if (hash != hash_)
    throw UploadRefused(
        UploadRefused::Why::Invalid,
        fmt::format("content_hash: the bytes uploaded hash to {}, not {}", hash, hash_));
  if (::fsync(fd_) != 0) throw std::runtime_error(systemError("cannot sync", temporary_));
  ::close(fd_);
  fd_ = -1;
  std::lock_guard lock(store_.mutex_);
  const bool known = store_.has(hash_);
  if (::rename(temporary_.c_str(), store_.blobPath(hash_).c_str()) != 0)
    throw std::runtime_error(systemError("cannot store", temporary_));
  done_ = true;
  if (!known) store_.storedBytes_ += total_;
}

std::filesystem::path AssetStore::layout(
    const google::protobuf::RepeatedPtrField<v1::AssetRef>& assets) const {
  std::string manifest;
  std::set<std::string> paths;
  for (int i = 0; i < assets.size(); ++i) {
    const v1::AssetRef& asset = assets[i];
    const std::string field = fmt::format("spec.uploaded_assets[{}]", i);
    const std::filesystem::path path = std::filesystem::path(asset.path()).lexically_normal();
    bool escapes = asset.path().empty() || path.is_absolute() || path == ".";
    for (const auto& part : path) escapes = escapes || part == "..";
    if (escapes)
      throw UploadRefused(UploadRefused::Why::Invalid,
                          fmt::format("{}.path: '{}' must be relative and stay below the scene's "
                                      "directory",
                                      field, asset.path()));
    if (!paths.insert(path.generic_string()).second)
      throw UploadRefused(UploadRefused::Why::Invalid,
                          fmt::format("{}.path: '{}' is named twice", field, asset.path()));
    requireContentHash(asset.content_hash(), field + ".content_hash");
    std::error_code error;
    const auto size = std::filesystem::file_size(blobPath(asset.content_hash()), error);
    if (error)
      throw UploadRefused(UploadRefused::Why::Invalid,
                          fmt::format("{}.content_hash: {} was not uploaded (UploadAsset first)",
                                      field, asset.content_hash()));
    if (size != asset.size())
      throw UploadRefused(UploadRefused::Why::Invalid,
                          fmt::format("{}.size: {} bytes, but the uploaded {} has {}", field,
                                      asset.size(), asset.content_hash(), size));
    manifest += path.generic_string() + '\0' + asset.content_hash() + '\0';
  }
  const std::filesystem::path root = directory_.parent_path() / "layouts" / contentHash(manifest);
  for (const auto& asset : assets) {
    const std::filesystem::path target =
        root / std::filesystem::path(asset.path()).lexically_normal();
    std::filesystem::create_directories(target.parent_path());
    std::error_code error;
    if (std::filesystem::equivalent(target, blobPath(asset.content_hash()), error)) continue;
    // Linked under a temporary name, then renamed: a half-made layout is never used.
    const std::filesystem::path temporary =
        target.string() + ".tmp-" + scheduler::secureRandomHex(4);
    std::filesystem::create_hard_link(blobPath(asset.content_hash()), temporary);
    std::filesystem::rename(temporary, target);
  }
  return root;
}

}  // namespace tessera::node
