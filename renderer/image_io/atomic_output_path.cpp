#include "renderer/image_io/atomic_output_path.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

std::atomic<unsigned long> temporaryCounter{0};

// Best effort: some file systems refuse fsync on directories, which costs only durability.
void syncPath(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void validateOutputDirectory(const std::filesystem::path& finalPath) {
  const std::filesystem::path directory =
      finalPath.parent_path().empty() ? std::filesystem::path(".") : finalPath.parent_path();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
    throw ImageIoError(fmt::format("{}: output directory {} does not exist", finalPath.string(),
                                   directory.string()));
}

AtomicOutputPath::AtomicOutputPath(std::filesystem::path finalPath, const char* suffix)
    : final_(std::move(finalPath)) {
  const std::string name = fmt::format("{}.{}-{}{}", final_.filename().string(), ::getpid(),
                                       temporaryCounter.fetch_add(1), suffix);
  temporary_ = final_.parent_path() / name;
}

AtomicOutputPath::~AtomicOutputPath() {
  if (!done_) discard();
}

void AtomicOutputPath::commit() {
  if (done_) throw ImageIoError(fmt::format("{}: already committed or discarded", final_.string()));
  syncPath(temporary_, O_RDONLY);
  if (::rename(temporary_.c_str(), final_.c_str()) != 0) {
    const int error = errno;
    discard();
    throw ImageIoError(fmt::format("{}: cannot move {} into place: {}", final_.string(),
                                   temporary_.filename().string(), std::strerror(error)));
  }
  done_ = true;
  const std::filesystem::path directory =
      final_.parent_path().empty() ? std::filesystem::path(".") : final_.parent_path();
  syncPath(directory, O_RDONLY | O_DIRECTORY);
}

void AtomicOutputPath::discard() {
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
  done_ = true;
}

}  // namespace tessera
