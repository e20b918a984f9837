#include "scheduler/tile_spool.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>

namespace tessera::scheduler {
namespace {

constexpr std::string_view kMagic = "TSPOOL01";
constexpr size_t kDigestBytes = 32;
constexpr size_t kTrailerBytes = kMagic.size() + 8 + kDigestBytes;
constexpr std::string_view kStagingSuffix = ".staging";

std::atomic<unsigned long> stagingCounter{0};

std::array<unsigned char, kDigestBytes> sha256(std::string_view bytes) {
  std::array<unsigned char, kDigestBytes> digest{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1 ||
      length != kDigestBytes)
    throw std::runtime_error("SHA-256 failed");
  return digest;
}

std::string trailer(std::string_view bytes) {
  std::string out(kMagic);
  const uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) out += static_cast<char>((size >> (8 * i)) & 0xff);
  const auto digest = sha256(bytes);
  out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return out;
}

std::string errnoText(int error) {
  return std::strerror(error);
}

// Reads the whole file, or returns false (errno set) when it cannot be opened or read.
bool readWhole(const std::filesystem::path& file, std::string& out) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  out.clear();
  struct stat info {};
  if (::fstat(fd, &info) == 0 && info.st_size > 0) out.reserve(static_cast<size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      errno = error;
      return false;
    }
    out.append(buffer, static_cast<size_t>(got));
  }
  ::close(fd);
  return true;
}

// The EXR bytes of a spooled file, or an explanation of why it is not a good one.
std::string unwrap(std::string contents, std::string& problem) {
  if (contents.size() < kTrailerBytes) {
    problem = fmt::format("is {} bytes, too short to hold a tile", contents.size());
    return {};
  }
  const std::string_view tail = std::string_view(contents).substr(contents.size() - kTrailerBytes);
  if (tail.substr(0, kMagic.size()) != kMagic) {
    problem = "has no spool trailer (truncated or overwritten)";
    return {};
  }
  uint64_t size = 0;
  for (int i = 0; i < 8; ++i)
    size |= static_cast<uint64_t>(static_cast<unsigned char>(tail[kMagic.size() + i])) << (8 * i);
  contents.resize(contents.size() - kTrailerBytes);
  if (size != contents.size()) {
    problem = fmt::format("holds {} bytes, its trailer says {}", contents.size(), size);
    return {};
  }
  const auto digest = sha256(contents);
  if (std::memcmp(digest.data(), tail.data() + kMagic.size() + 8, kDigestBytes) != 0) {
    problem = "does not match its SHA-256 (damaged)";
    return {};
  }
  return contents;
}

}  // namespace

TileSpool::TileSpool(std::filesystem::path directory, std::shared_ptr<const FileOps> ops)
    : directory_(std::move(directory)), ops_(std::move(ops)) {
  std::filesystem::create_directories(directory_);
}

std::filesystem::path TileSpool::path(const std::string& jobId, TaskId taskId) const {
  return directory_ / jobId / (std::to_string(taskId) + ".exr");
}

TileSpool::Staged::~Staged() {
  if (done_) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

TileSpool::Staged::Staged(Staged&& other) noexcept
    : temporary_(std::move(other.temporary_)),
      target_(std::move(other.target_)),
      ops_(std::move(other.ops_)),
      done_(other.done_) {
  other.done_ = true;
}

void TileSpool::Staged::publish() {
  if (done_) throw SpoolWriteError(fmt::format("{}: already published", target_.string()));
  if (::rename(temporary_.c_str(), target_.c_str()) != 0)
    throw SpoolWriteError(fmt::format("cannot move spooled tile {} into place: {}",
                                      target_.string(), errnoText(errno)));
  done_ = true;
  // The rename reaches the disk with the directory; a lost rename only costs a re-render.
  const int fd = ::open(target_.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ops_->fsync(fd);
    ::close(fd);
  }
}

TileSpool::Staged TileSpool::stage(const std::string& jobId, TaskId taskId,
                                   std::string_view bytes) const {
  const std::filesystem::path target = path(jobId, taskId);
  std::error_code made;
  std::filesystem::create_directories(target.parent_path(), made);
  if (made)
    throw SpoolWriteError(fmt::format("cannot create spool directory {}: {}",
                                      target.parent_path().string(), made.message()));
  const std::filesystem::path temporary =
      target.parent_path() / fmt::format("{}.{}-{}{}", target.filename().string(), ::getpid(),
                                         stagingCounter.fetch_add(1), kStagingSuffix);
  Staged staged(temporary, target, ops_);  // removes the temporary file on any error below
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw SpoolWriteError(
        fmt::format("cannot create spooled tile {}: {}", temporary.string(), errnoText(errno)));
  auto fail = [&](const char* call, int error) {
    ops_->close(fd);
    return SpoolWriteError(
        fmt::format("spooling tile {}: {} failed: {}", target.string(), call, errnoText(error)));
  };
  const std::string tail = trailer(bytes);
  for (std::string_view part : {bytes, std::string_view(tail)}) {
    while (!part.empty()) {
      const ssize_t wrote = ops_->write(fd, part.data(), part.size());
      if (wrote < 0 && errno == EINTR) continue;
      if (wrote <= 0) throw fail("write", wrote < 0 ? errno : ENOSPC);
      part.remove_prefix(static_cast<size_t>(wrote));
    }
  }
  if (ops_->fsync(fd) != 0) throw fail("fsync", errno);
  if (ops_->close(fd) != 0)
    throw SpoolWriteError(
        fmt::format("spooling tile {}: close failed: {}", target.string(), errnoText(errno)));
  // Read back what the file system holds: the bytes the worker sent, and nothing else.
  std::string contents;
  if (!readWhole(temporary, contents))
    throw SpoolWriteError(fmt::format("spooling tile {}: cannot read it back: {}", target.string(),
                                      errnoText(errno)));
  std::string problem;
  const std::string back = unwrap(std::move(contents), problem);
  if (!problem.empty() || back != bytes)
    throw SpoolWriteError(fmt::format("spooling tile {}: the file read back {}", target.string(),
                                      problem.empty() ? "differs from the upload" : problem));
  return staged;
}

void TileSpool::write(const std::string& jobId, TaskId taskId, std::string_view bytes) const {
  stage(jobId, taskId, bytes).publish();
}

std::string TileSpool::read(const std::string& jobId, TaskId taskId) const {
  const std::filesystem::path source = path(jobId, taskId);
  std::string contents;
  if (!readWhole(source, contents))
    throw SpoolTileUnusable(taskId, fmt::format("spooled tile {} is missing or unreadable: {}",
                                                source.string(), errnoText(errno)));
  std::string problem;
  std::string bytes = unwrap(std::move(contents), problem);
  if (!problem.empty())
    throw SpoolTileUnusable(taskId, fmt::format("spooled tile {} {}", source.string(), problem));
  return bytes;
}

void TileSpool::removeJob(const std::string& jobId) const {
  std::error_code ignored;  // a spool left behind wastes disk but breaks nothing
  std::filesystem::remove_all(directory_ / jobId, ignored);
}

int TileSpool::removeTemporaries() const {
  int removed = 0;
  std::error_code error;
  for (const auto& job : std::filesystem::directory_iterator(directory_, error)) {
    if (!job.is_directory(error)) continue;
    for (const auto& file : std::filesystem::directory_iterator(job.path(), error)) {
      const std::string name = file.path().filename().string();
      if (name.size() > kStagingSuffix.size() &&
          name.compare(name.size() - kStagingSuffix.size(), kStagingSuffix.size(),
                       kStagingSuffix) == 0 &&
          std::filesystem::remove(file.path(), error))
        ++removed;
    }
  }
  return removed;
}

std::vector<std::string> TileSpool::jobs() const {
  std::vector<std::string> ids;
  std::error_code error;
  for (const auto& job : std::filesystem::directory_iterator(directory_, error))
    if (job.is_directory(error)) ids.push_back(job.path().filename().string());
  return ids;
}

}  // namespace tessera::scheduler
