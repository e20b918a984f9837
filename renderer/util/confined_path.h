#pragma once
// One rule for every file the renderer and the farm read or write on a user's behalf: the path
// is normalised, its symbolic links are resolved, and the result must lie beneath a root
// directory (itself resolved). Files are then opened relative to the root without following any
// link (openat2 RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS | RESOLVE_NO_MAGICLINKS), so a link swapped
// in after the check cannot redirect the open. Only regular files qualify: FIFOs, devices,
// directories and anything on /proc or /sys are refused.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tessera {

// `field` names what held the path (a scene field, a CLI option); the message says what was
// expected.
struct ConfinedPathError : std::runtime_error {
  ConfinedPathError(std::string field, std::string problem)
      : std::runtime_error(field + ": " + problem),
        field(std::move(field)),
        problem(std::move(problem)) {}
  std::string field;
  std::string problem;
};

// An open file descriptor, closed on destruction.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  explicit operator bool() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// `path` (relative to `root`, or absolute) normalised and resolved. It must lie beneath the
// resolved `root`, which must be an existing directory. Components that do not exist yet are
// kept as written (an output about to be created); a dangling link is refused. Throws
// ConfinedPathError. An empty `path` means the root itself.
std::filesystem::path confinedPath(const std::filesystem::path& root, const std::string& path,
                                   const std::string& field);

struct ConfinedFile {
  UniqueFd fd;                 // open for reading
  std::filesystem::path path;  // resolved, beneath the root
  uint64_t size = 0;
};

// Opens an existing regular file under the rule above. Throws ConfinedPathError when the path
// leaves the root, does not exist, or is not a regular file.
ConfinedFile openConfined(const std::filesystem::path& root, const std::string& path,
                          const std::string& field);

// The whole file read through openConfined; refuses files larger than `maxBytes`.
std::string readConfined(const std::filesystem::path& root, const std::string& path,
                         const std::string& field, uint64_t maxBytes = UINT64_MAX);
// The rest of an opened file, the same way.
std::string readWhole(ConfinedFile& file, const std::string& field, uint64_t maxBytes = UINT64_MAX);

// For a file about to be written: the root (the operator's choice) is created if missing, the
// file's directories beneath it (never through a link), and the resolved path returned. Refuses an
// existing target that is not a regular file.
std::filesystem::path confinedOutputPath(const std::filesystem::path& root, const std::string& path,
                                         const std::string& field);

namespace detail {
// Tests set it to take the path used on kernels without openat2 (before Linux 5.6).
extern bool gConfinedPathWithoutOpenat2;
}  // namespace detail

}  // namespace tessera
