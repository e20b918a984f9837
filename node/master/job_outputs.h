#pragma once
// The finished files of a job as a client fetches them: every assembled frame and its PNG
// preview, with size and SHA-256, streamed in chunks from beneath the output root. Hashes are
// cached by (path, size, modification time), so listing a long sequence again reads nothing.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "scheduler/job_record.h"
#include "tessera/v1/farm.pb.h"

namespace tessera::node {

// A path the request named is not one of the job's finished files.
struct NotAnOutput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class JobOutputs {
 public:
  explicit JobOutputs(std::filesystem::path outputRoot) : outputRoot_(std::move(outputRoot)) {}

  // The job's frames in place (`outputs` from its status) and their previews, in frame order.
  std::vector<v1::OutputFile> list(const scheduler::JobRecord& job,
                                   const std::vector<std::string>& outputs);

  // Streams `path` (one of `outputs` or its preview) from `offset` in chunks of at most
  // `chunkBytes`; `send(piece, totalBytes)` returns false to stop. Throws NotAnOutput, or
  // ConfinedPathError when the file is gone.
  void stream(const scheduler::JobRecord& job, const std::vector<std::string>& outputs,
              const std::string& path, uint64_t offset, uint32_t chunkBytes,
              const std::function<bool(std::string_view, uint64_t)>& send) const;

 private:
  struct CachedHash {
    uint64_t size = 0;
    int64_t modifiedNs = 0;
    std::string hash;
  };
  std::string hashOf(const std::string& path, uint64_t size, int64_t modifiedNs);

  std::filesystem::path outputRoot_;
  std::mutex mutex_;
  std::map<std::string, CachedHash> hashes_;
};

}  // namespace tessera::node
