#pragma once
// A worker's cache of scenes and assets by content hash: each blob is fetched from the master
// once, verified against its hash, and kept on disk; a job's asset tree is laid out from it.
// The directory is private (0700, owned by this user). A blob found on disk is hashed again
// before its first use by this process, and every file is written under a unique temporary
// name, so workers may share the cache.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "tessera/v1/farm.pb.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

class AssetCache {
 public:
  // `fetch` returns a blob's bytes from the master (throws on failure).
  using Fetch = std::function<std::string(const std::string& contentHash)>;
  AssetCache(std::filesystem::path directory, Fetch fetch);

  // The scene with this hash (parsed once). Throws std::runtime_error on a bad blob.
  std::shared_ptr<const v1::Scene> scene(const std::string& sceneHash);
  // Any blob's bytes (radiosity round inputs and solutions): fetched once, then from disk.
  std::string bytes(const std::string& contentHash);
  // A directory holding the task's assets at their relative paths.
  std::filesystem::path assetRoot(const v1::TaskAssignment& task);

  uint64_t fetches() const;
  // Blobs found on disk with bytes that did not match their hash (and fetched again).
  uint64_t rejected() const;

 private:
  std::filesystem::path blob(const std::string& contentHash);

  std::filesystem::path directory_;
  Fetch fetch_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const v1::Scene>> scenes_;
  std::map<std::string, std::filesystem::path> roots_;
  std::set<std::string> verified_;  // blobs whose bytes this process has checked
  uint64_t fetches_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace tessera::node
