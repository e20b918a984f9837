#pragma once
// Content-addressed blobs the master serves to workers with GetAsset: serialized scenes (kept
// in memory, small) and asset files (read from disk when asked, through the asset root's
// confinement, so a link planted after submission cannot redirect the read).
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
  // The asset at `relative` beneath `root`.
  void addFile(const std::string& contentHash, const std::filesystem::path& root,
               const std::string& relative);
  // The whole blob, or nullopt when the hash is unknown, the file vanished, changed, or now
  // leaves its root.
  std::optional<std::string> read(const std::string& contentHash) const;

 private:
  struct FileBlob {
    std::filesystem::path root;
    std::string relative;
  };
  mutable std::mutex mutex_;
  std::map<std::string, std::string> bytes_;
  std::map<std::string, FileBlob> files_;
};

}  // namespace tessera::node
