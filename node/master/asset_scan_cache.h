#pragma once
// What the master learnt from reading an asset file (its hash and size), remembered by the file's
// identity (device, inode, size, modification and change times), so that submitting the same assets
// again, or resuming jobs after a restart, does not read and hash them again. A file written since
// has a new identity and is read afresh.
#include <sys/stat.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace tessera::node {

struct AssetScan {
  std::string contentHash;
  uint64_t size = 0;
};

class AssetScanCache {
 public:
  using Key = std::tuple<uint64_t, uint64_t, int64_t, int64_t, int64_t, int64_t, int64_t>;
  static Key keyOf(const struct stat& info) {
    return {static_cast<uint64_t>(info.st_dev),
            static_cast<uint64_t>(info.st_ino),
            static_cast<int64_t>(info.st_size),
            info.st_mtim.tv_sec,
            info.st_mtim.tv_nsec,
            info.st_ctim.tv_sec,
            info.st_ctim.tv_nsec};
  }

  std::optional<AssetScan> find(const Key& key) const {
    std::lock_guard lock(mutex_);
    auto it = scans_.find(key);
    if (it == scans_.end()) return std::nullopt;
    ++hits_;
    return it->second;
  }
  void add(const Key& key, AssetScan scan) {
    std::lock_guard lock(mutex_);
    if (scans_.size() >= kMaxEntries) scans_.clear();  // bounded; refilled on demand
    scans_[key] = std::move(scan);
  }
  uint64_t hits() const {
    std::lock_guard lock(mutex_);
    return hits_;
  }

 private:
  static constexpr size_t kMaxEntries = 100000;
  mutable std::mutex mutex_;
  std::map<Key, AssetScan> scans_;
  mutable uint64_t hits_ = 0;
};

}  // namespace tessera::node
