#include "node/master/job_outputs.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "node/common/content_hash.h"
#include "renderer/util/confined_path.h"
#include "scheduler/output_pattern.h"

namespace tessera::node {
namespace {

// Hashes kept for this many files at most; beyond, the cache starts again.
constexpr size_t kMaxCachedHashes = 100000;

int64_t modifiedNs(int fd) {
  struct stat info {};
  if (::fstat(fd, &info) != 0) return 0;
  return static_cast<int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
}

// Reads [offset, end) of `file` in pieces of at most `chunkBytes`; `consume` returns false to
// stop. Throws std::runtime_error naming the path on a read error.
void readPieces(const ConfinedFile& file, const std::string& path, uint64_t offset,
                uint32_t chunkBytes, const std::function<bool(std::string_view)>& consume) {
  std::string buffer(std::max<uint32_t>(chunkBytes, 1), '\0');
  while (offset < file.size) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buffer.size(), file.size - offset));
    const ssize_t got = ::pread(file.fd.get(), buffer.data(), want, static_cast<off_t>(offset));
    if (got < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
    }
    if (got == 0) break;  // shortened meanwhile: the client's hash check tells
    offset += static_cast<uint64_t>(got);
    if (!consume(std::string_view(buffer.data(), static_cast<size_t>(got)))) return;
  }
}

// The frame and preview paths a client may fetch of this job, with the frame of each.
std::vector<std::pair<std::string, int>> fetchable(const scheduler::JobRecord& job,
                                                   const std::vector<std::string>& outputs) {
  const bool several = job.frameCount() > 1;
  std::vector<std::pair<std::string, int>> files;
  for (int frame : job.frameList()) {
    const std::string path = scheduler::framePath(job.spec.output_pattern(), frame, several);
    if (std::find(outputs.begin(), outputs.end(), path) == outputs.end()) continue;
    files.emplace_back(path, frame);
    if (job.spec.write_preview()) files.emplace_back(scheduler::previewPath(path), frame);
  }
  return files;
}

}  // namespace

std::string JobOutputs::hashOf(const std::string& path, uint64_t size, int64_t modified) {
  {
    std::lock_guard lock(mutex_);
    auto it = hashes_.find(path);
    if (it != hashes_.end() && it->second.size == size && it->second.modifiedNs == modified)
      return it->second.hash;
  }
  ConfinedFile file = openConfined(outputRoot_, path, "path");
  ContentHasher hasher;
  readPieces(file, path, 0, 1u << 20, [&](std::string_view piece) {
    hasher.update(piece);
    return true;
  });
  std::string hash = hasher.finish();
  std::lock_guard lock(mutex_);
  if (hashes_.size() >= kMaxCachedHashes) hashes_.clear();
  hashes_[path] = {size, modified, hash};
  return hash;
}

std::vector<v1::OutputFile> JobOutputs::list(const scheduler::JobRecord& job,
                                             const std::vector<std::string>& outputs) {
  std::vector<v1::OutputFile> files;
  for (const auto& [path, frame] : fetchable(job, outputs)) {
    uint64_t size = 0;
    int64_t modified = 0;
    try {
      const ConfinedFile file = openConfined(outputRoot_, path, "path");
      size = file.size;
      modified = modifiedNs(file.fd.get());
    } catch (const ConfinedPathError&) {
      continue;  // a preview that could not be written, or a frame an operator removed
    }
    v1::OutputFile entry;
    entry.set_path(path);
    entry.set_size(size);
    entry.set_content_hash(hashOf(path, size, modified));
    entry.set_kind(path.size() >= 4 && path.compare(path.size() - 4, 4, ".png") == 0 ? "preview"
                                                                                     : "frame");
    entry.set_frame(frame);
    files.push_back(std::move(entry));
  }
  return files;
}

void JobOutputs::stream(const scheduler::JobRecord& job, const std::vector<std::string>& outputs,
                        const std::string& path, uint64_t offset, uint32_t chunkBytes,
                        const std::function<bool(std::string_view, uint64_t)>& send) const {
  bool known = false;
  for (const auto& [candidate, frame] : fetchable(job, outputs)) known = known || candidate == path;
  if (!known)
    throw NotAnOutput(
        fmt::format("path: '{}' is not a finished frame or preview of job {}", path, job.id));
  const ConfinedFile file = openConfined(outputRoot_, path, "path");
  if (offset > file.size)
    throw NotAnOutput(
        fmt::format("offset: {} is beyond the end of '{}' ({} bytes)", offset, path, file.size));
  bool first = true;
  if (offset == file.size) {
    send({}, file.size);
    return;
  }
  readPieces(file, path, offset, chunkBytes, [&](std::string_view piece) {
    const bool more = send(piece, first ? file.size : 0);
    first = false;
    return more;
  });
}

}  // namespace tessera::node
