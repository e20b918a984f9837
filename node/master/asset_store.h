#pragma once
// Files clients upload for their jobs (UploadAsset), kept by content hash in the master's data
// directory (assets/<sha256>), so each file crosses the network once however many jobs use it.
// A job names its uploaded files by the paths its scene uses; layout() links them into a
// directory of that shape (layouts/<hash of the list>/...), which then serves as the job's asset
// root, so the master finds the scene's files with the one shared list (renderer/scene_files.h)
// exactly as for files under --asset-root.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// An upload the store refuses: too large, over the store's limit, or bytes that do not have the
// hash named. The message names the field or the limit.
struct UploadRefused : std::runtime_error {
  enum class Why { Invalid, TooLarge };
  UploadRefused(Why why, const std::string& message) : std::runtime_error(message), why(why) {}
  Why why;
};

class AssetStore {
 public:
  // `maxFileBytes` per upload, `maxTotalBytes` for the whole store.
  AssetStore(std::filesystem::path directory, uint64_t maxFileBytes, uint64_t maxTotalBytes);

  bool has(const std::string& contentHash) const;
  // Of `hashes`, those not stored yet (each once, in the order given). Throws UploadRefused for
  // a hash that is not 64 lower-case hex digits.
  std::vector<std::string> missing(const std::vector<std::string>& hashes) const;

  // One upload in progress: bytes go to a temporary file, checked against the hash and the
  // size announced before it is renamed into place.
  class Upload {
   public:
    Upload(AssetStore& store, std::string contentHash, uint64_t totalBytes);
    ~Upload();
    Upload(const Upload&) = delete;
    Upload& operator=(const Upload&) = delete;
    void write(std::string_view bytes);  // throws UploadRefused beyond the announced size
    void finish();                       // throws UploadRefused on a short or wrong upload

   private:
    AssetStore& store_;
    std::string hash_;
    uint64_t total_ = 0, received_ = 0;
    std::filesystem::path temporary_;
    int fd_ = -1;
    struct Hasher;
    std::unique_ptr<Hasher> hasher_;
    bool done_ = false;
  };

  // The directory of links for a job's uploaded files. Throws UploadRefused naming
  // `spec.uploaded_assets[i]` for a path that is absolute, leaves the directory, repeats, or a
  // hash not stored or of another size.
  std::filesystem::path layout(
      const google::protobuf::RepeatedPtrField<v1::AssetRef>& assets) const;

  uint64_t storedBytes() const;

 private:
  std::filesystem::path blobPath(const std::string& contentHash) const;

  std::filesystem::path directory_;
  uint64_t maxFileBytes_, maxTotalBytes_;
  mutable std::mutex mutex_;
  uint64_t storedBytes_ = 0;
  uint64_t reservedBytes_ = 0;  // announced by uploads in progress
};

}  // namespace tessera::node
