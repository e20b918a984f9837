#pragma once
// Content-addressed blobs the master serves to workers with GetAsset: serialized scenes (kept
// in memory, small) and asset files (read from disk when asked).
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace tessera::node {

class BlobStore {
 public:
  // Returns the content hash of `bytes`.
  std::string addBytes(std::string bytes);
  void addFile(const std::string& contentHash, const std::filesystem::path& file);
  // The whole blob, or nullopt when the hash is unknown (or the file vanished).
  std::optional<std::string> read(const std::string& contentHash) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::string> bytes_;
  std::map<std::string, std::filesystem::path> files_;
};

}  // namespace tessera::node
