#include "node/worker/asset_cache.h"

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

void writeWhole(const std::filesystem::path& file, const std::string& bytes) {
  std::filesystem::create_directories(file.parent_path());
  const auto temporary = file.string() + ".part";
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!stream) throw std::runtime_error("cannot write cache file " + temporary);
  }
  std::filesystem::rename(temporary, file);
}

void checkHash(const std::string& hash) {
  if (hash.size() != 64 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("asset cache: '" + hash + "' is not a SHA-256 content hash");
}

}  // namespace

AssetCache::AssetCache(std::filesystem::path directory, Fetch fetch)
    : directory_(std::move(directory)), fetch_(std::move(fetch)) {
  std::filesystem::create_directories(directory_ / "blobs");
}

std::filesystem::path AssetCache::blob(const std::string& hash) {
  checkHash(hash);
  const auto file = directory_ / "blobs" / hash;
  if (std::filesystem::exists(file)) return file;
  const std::string bytes = fetch_(hash);
  ++fetches_;
  if (contentHash(bytes) != hash)
    throw std::runtime_error("asset cache: blob " + hash + " arrived with a different hash");
  writeWhole(file, bytes);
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

std::filesystem::path AssetCache::assetRoot(const v1::TaskAssignment& task) {
  std::lock_guard lock(mutex_);
  if (auto it = roots_.find(task.scene_hash()); it != roots_.end()) return it->second;
  checkHash(task.scene_hash());
  const auto root = directory_ / "roots" / task.scene_hash();
  std::filesystem::create_directories(root);
  for (const auto& asset : task.assets()) {
    const auto target = confinedOutputPath(root, asset.path(), "assets.path");
    if (std::filesystem::exists(target)) continue;
    // Hard links share the blob's bytes; copy when the cache spans file systems.
    std::error_code linkError;
    const auto source = blob(asset.content_hash());
    std::filesystem::create_hard_link(source, target, linkError);
    if (linkError) std::filesystem::copy_file(source, target);
  }
  roots_[task.scene_hash()] = root;
  return root;
}

uint64_t AssetCache::fetches() const {
  std::lock_guard lock(mutex_);
  return fetches_;
}

}  // namespace tessera::node
