#pragma once
// Content-addressed blobs the master serves to workers with GetAsset: serialized scenes (kept
// in memory, small) and asset files (read from disk when asked, through the asset root's
// confinement, so a link planted after submission cannot redirect the read).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace tessera::node {

class BlobStore {
 public:
  // Returns the content hash of `bytes`. Every add is one reference, given back by release().
  std::string addBytes(std::string bytes);
  // The asset at `relative` beneath `root`.
  void addFile(const std::string& contentHash, const std::filesystem::path& root,
               const std::string& relative);
  // Drops one reference; a blob nobody refers to any more is forgotten (its bytes freed).
  void release(const std::string& contentHash);
  size_t size() const;  // blobs known
  enum class Streamed {
    Sent,     // every piece went out and the bytes had the hash
    Unknown,  // no blob with this hash
    Refused,  // the file vanished or now leaves its root; nothing was sent
    Changed,  // the bytes sent did not have the hash (the file was edited since submission)
    Stopped,  // `send` returned false (the receiver went away)
  };
  // Sends the blob in pieces of at most `pieceBytes` through `send(piece, totalBytes)`. A file
  // is read one piece at a time, so a large asset never sits whole in memory; its hash is
  // checked as it goes, and a receiver must check it too (Changed is known only at the end).
  Streamed stream(
      const std::string& contentHash, size_t pieceBytes,
      const std::function<bool(std::string_view piece, uint64_t totalBytes)>& send) const;
  // The whole blob, or nullopt when the hash is unknown, the file vanished, changed, or now
  // leaves its root.
  std::optional<std::string> read(const std::string& contentHash) const;

 private:
  struct FileBlob {
    std::filesystem::path root;
    std::string relative;
  };
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const std::string>> bytes_;  // shared: sent unlocked
  std::map<std::string, FileBlob> files_;
  std::map<std::string, uint64_t> references_;
};

}  // namespace tessera::node
