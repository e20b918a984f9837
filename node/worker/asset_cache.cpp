#include "node/worker/asset_cache.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "node/common/content_hash.h"
#include "renderer/util/confined_path.h"

namespace tessera::node {
namespace {

std::string readWhole(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), {});
}

// A temporary name beside `file` that no other process or thread uses at the same time
// (workers may share one cache directory).
std::filesystem::path temporaryName(const std::filesystem::path& file) {
  static std::atomic<uint64_t> counter{0};
  return file.string() + fmt::format(".part-{}-{}", getpid(), counter++);
}

void writeWhole(const std::filesystem::path& file, const std::string& bytes) {
  std::filesystem::create_directories(file.parent_path());
  const auto temporary = temporaryName(file);
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!stream) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("cannot write cache file " + temporary.string());
    }
  }
  std::filesystem::rename(temporary, file);
}

// The cache holds the scenes and assets of other people's jobs: only its owner may read it,
// and a directory someone else owns (planted in a shared /tmp) is refused.
void makePrivateDirectory(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  struct stat info {};
  if (::lstat(directory.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
    throw std::runtime_error("asset cache: " + directory.string() + " is not a directory");
  if (info.st_uid != ::geteuid())
    throw std::runtime_error(fmt::format("asset cache: {} belongs to uid {}, not to this user",
                                         directory.string(), info.st_uid));
  if ((info.st_mode & 07777) != 0700 && ::chmod(directory.c_str(), 0700) != 0)
    throw std::runtime_error("asset cache: cannot make " + directory.string() + " private");
}

bool holdsHash(const std::filesystem::path& file, const std::string& hash) {
  return contentHash(readWhole(file)) == hash;
}

void checkHash(const std::string& hash) {
  if (hash.size() != 64 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("asset cache: '" + hash + "' is not a SHA-256 content hash");
}

}  // namespace

AssetCache::AssetCache(std::filesystem::path directory, Fetch fetch)
    : directory_(std::move(directory)), fetch_(std::move(fetch)) {
  makePrivateDirectory(directory_);
  std::filesystem::create_directories(directory_ / "blobs");
}

std::filesystem::path AssetCache::blob(const std::string& hash) {
  checkHash(hash);
  const auto file = directory_ / "blobs" / hash;
  // A file left by an earlier run (or another worker) is trusted only once its bytes are
  // checked, once per process; a damaged one is fetched again.
  if (verified_.count(hash) > 0) return file;
  if (std::filesystem::exists(file)) {
    if (holdsHash(file, hash)) {
      verified_.insert(hash);
      return file;
    }
    ++rejected_;
    std::filesystem::remove(file);
  }
  const std::string bytes = fetch_(hash);
  ++fetches_;
  if (contentHash(bytes) != hash)
    throw std::runtime_error("asset cache: blob " + hash + " arrived with a different hash");
  writeWhole(file, bytes);
  verified_.insert(hash);
  return file;
}

std::shared_ptr<const v1::Scene> AssetCache::scene(const std::string& sceneHash) {
  std::lock_guard lock(mutex_);
  if (auto it = scenes_.find(sceneHash); it != scenes_.end()) return it->second;
  auto scene = std::make_shared<v1::Scene>();
  if (!scene->ParseFromString(readWhole(blob(sceneHash))))
    throw std::runtime_error("asset cache: scene " + sceneHash + " does not parse");
  scenes_[sceneHash] = scene;
  return scene;
}

std::string AssetCache::bytes(const std::string& contentHash) {
  std::lock_guard lock(mutex_);
  return readWhole(blob(contentHash));
}

std::filesystem::path AssetCache::assetRoot(const v1::TaskAssignment& task) {
  std::lock_guard lock(mutex_);
  if (auto it = roots_.find(task.scene_hash()); it != roots_.end()) return it->second;
  checkHash(task.scene_hash());
  const auto root = directory_ / "roots" / task.scene_hash();
  // A scene without files reads nothing from its root: no directory is made for it.
  if (!task.assets().empty()) std::filesystem::create_directories(root);
  for (const auto& asset : task.assets()) {
    const auto target = confinedOutputPath(root, asset.path(), "assets.path");
    const auto source = blob(asset.content_hash());
    std::error_code error;
    if (std::filesystem::equivalent(source, target, error)) continue;
    if (std::filesystem::exists(target) && holdsHash(target, asset.content_hash())) continue;
    // Hard links share the blob's bytes; copy when the cache spans file systems. Either is
    // made under a name of its own, then renamed over whatever (damaged) file was there.
    const auto temporary = temporaryName(target);
    std::filesystem::create_hard_link(source, temporary, error);
    if (error) std::filesystem::copy_file(source, temporary);
    std::filesystem::rename(temporary, target);
  }
  roots_[task.scene_hash()] = root;
  return root;
}

uint64_t AssetCache::fetches() const {
  std::lock_guard lock(mutex_);
  return fetches_;
}

uint64_t AssetCache::rejected() const {
  std::lock_guard lock(mutex_);
  return rejected_;
}

}  // namespace tessera::node
