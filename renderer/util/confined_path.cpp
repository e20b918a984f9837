#include "renderer/util/confined_path.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <linux/magic.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace tessera {
namespace fs = std::filesystem;

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

namespace detail {
bool gConfinedPathWithoutOpenat2 = false;
}

namespace {

std::string quoted(const std::string& path) {
  return "'" + path + "'";
}

bool isBeneath(const fs::path& candidate, const fs::path& base) {
  auto c = candidate.begin();
  for (auto b = base.begin(); b != base.end(); ++b, ++c) {
    if (b->empty()) continue;  // a trailing separator
    if (c == candidate.end() || *c != *b) return false;
  }
  return true;
}

fs::path realPath(const fs::path& path) {
  char buffer[PATH_MAX];
  if (!::realpath(path.c_str(), buffer)) return {};
  return fs::path(buffer);
}

fs::path resolvedRoot(const fs::path& root, const std::string& field) {
  const fs::path resolved = realPath(root.empty() ? fs::path(".") : root);
  if (resolved.empty())
    throw ConfinedPathError(field, fmt::format("root directory '{}' cannot be resolved: {}",
                                               root.string(), std::strerror(errno)));
  struct stat info {};
  if (::stat(resolved.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
    throw ConfinedPathError(field, fmt::format("root '{}' is not a directory", root.string()));
  return resolved;
}

// Pseudo file systems whose "regular files" are process state (/proc/self/environ holds a
// process's secrets), never scene data or outputs.
bool isPseudoFileSystem(const fs::path& resolved) {
  for (const char* top : {"/proc", "/sys", "/dev"})
    if (isBeneath(resolved, top)) return true;
  return false;
}

const char* typeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

struct Resolution {
  fs::path root;      // resolved root
  fs::path resolved;  // resolved path, beneath root
};

Resolution resolve(const fs::path& root, const std::string& path, const std::string& field) {
  if (path.find('\0') != std::string::npos) throw ConfinedPathError(field, "contains a NUL byte");
  Resolution out;
  out.root = resolvedRoot(root, field);
  const fs::path absoluteRoot = fs::absolute(root.empty() ? fs::path(".") : root);
  fs::path joined = path.empty() ? absoluteRoot : absoluteRoot / fs::path(path);
  joined = joined.lexically_normal();
  if (!joined.has_filename() && joined != joined.root_path()) joined = joined.parent_path();
  // The longest prefix that exists is resolved by the kernel; the rest is kept as written.
  fs::path prefix = joined;
  fs::path rest;
  while (true) {
    struct stat info {};
    if (::lstat(prefix.c_str(), &info) == 0) {
      if (S_ISLNK(info.st_mode) && ::stat(prefix.c_str(), &info) != 0)
        throw ConfinedPathError(field, fmt::format("{} is a symbolic link to nothing",
                                                   quoted(path.empty() ? "." : path)));
      if (!rest.empty() && !S_ISDIR(info.st_mode) && ::stat(prefix.c_str(), &info) == 0 &&
          !S_ISDIR(info.st_mode))
        throw ConfinedPathError(
            field, fmt::format("{} passes through {}, which is not a directory", quoted(path),
                               quoted(prefix.lexically_relative(absoluteRoot).string())));
      break;
    }
    // ENOTDIR: a component further up is a file, reported when the walk reaches it.
    if (errno != ENOENT && errno != ENOTDIR) {
      throw ConfinedPathError(field, fmt::format("{}: {}", quoted(path), std::strerror(errno)));
    }
    if (prefix == prefix.root_path() || prefix.empty()) break;
    rest = rest.empty() ? prefix.filename() : prefix.filename() / rest;
    prefix = prefix.parent_path();
  }
  const fs::path real = realPath(prefix);
  if (real.empty())
    throw ConfinedPathError(field, fmt::format("{}: {}", quoted(path), std::strerror(errno)));
  out.resolved = rest.empty() ? real : (real / rest).lexically_normal();
  if (!isBeneath(out.resolved, out.root)) {
    const bool lexicallyInside =
        isBeneath(joined, absoluteRoot.lexically_normal()) || isBeneath(joined, out.root);
    throw ConfinedPathError(
        field,
        lexicallyInside
            ? fmt::format("{} leaves the root directory through a symbolic link", quoted(path))
            : fmt::format("{} is outside the root directory '{}'", quoted(path), root.string()));
  }
  if (isPseudoFileSystem(out.resolved))
    throw ConfinedPathError(field, fmt::format("{} is on /proc, /sys or /dev", quoted(path)));
  return out;
}

std::string relativeToRoot(const Resolution& r) {
  const fs::path relative = r.resolved.lexically_relative(r.root);
  return relative.empty() ? std::string(".") : relative.string();
}

UniqueFd openRoot(const fs::path& root, const std::string& field) {
  UniqueFd fd(::open(root.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC));
  if (!fd)
    throw ConfinedPathError(field, fmt::format("cannot open root directory '{}': {}", root.string(),
                                               std::strerror(errno)));
  return fd;
}

// openat2 beneath `directory` with no link followed at all: the path was resolved already, so a
// link found now was swapped in after the check. -1 with errno ENOSYS when the kernel lacks it.
int openBeneath(int directory, const std::string& relative, uint64_t flags) {
  if (detail::gConfinedPathWithoutOpenat2) {
    errno = ENOSYS;
    return -1;
  }
  open_how how{};
  how.flags = flags;
  how.resolve = RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS | RESOLVE_NO_MAGICLINKS;
  return static_cast<int>(::syscall(SYS_openat2, directory, relative.c_str(), &how, sizeof how));
}

std::string openError(const std::string& path, int error) {
  switch (error) {
    case ENOENT:
      return fmt::format("{} not found", quoted(path));
    case ELOOP:
    case EXDEV:
      return fmt::format("{} became a symbolic link while being opened", quoted(path));
    case ENOTDIR:
      return fmt::format("{} passes through something that is not a directory", quoted(path));
    default:
      return fmt::format("cannot open {}: {}", quoted(path), std::strerror(error));
  }
}

}  // namespace

fs::path confinedPath(const fs::path& root, const std::string& path, const std::string& field) {
  return resolve(root, path, field).resolved;
}

ConfinedFile openConfined(const fs::path& root, const std::string& path, const std::string& field) {
  const Resolution r = resolve(root, path, field);
  // O_NONBLOCK: opening a FIFO must not wait for a writer before it can be refused.
  const uint64_t flags = O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK | O_NOFOLLOW;
  const UniqueFd rootFd = openRoot(r.root, field);
  UniqueFd fd(openBeneath(rootFd.get(), relativeToRoot(r), flags));
  if (!fd && errno == ENOSYS) {
    // Without openat2: the last component is opened without following a link, and the file
    // opened must be the one the resolved path names now (no component was swapped).
    fd = UniqueFd(::open(r.resolved.c_str(), static_cast<int>(flags)));
    if (fd) {
      struct stat opened {
      }, named{};
      if (realPath(r.resolved) != r.resolved || ::fstat(fd.get(), &opened) != 0 ||
          ::stat(r.resolved.c_str(), &named) != 0 || opened.st_dev != named.st_dev ||
          opened.st_ino != named.st_ino)
        throw ConfinedPathError(field, openError(path, ELOOP));
    }
  }
  if (!fd) throw ConfinedPathError(field, openError(path, errno));
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0)
    throw ConfinedPathError(field,
                            fmt::format("cannot stat {}: {}", quoted(path), std::strerror(errno)));
  if (!S_ISREG(info.st_mode))
    throw ConfinedPathError(
        field, fmt::format("{} is {}, not a regular file", quoted(path), typeName(info.st_mode)));
  struct statfs fileSystem {};
  if (::fstatfs(fd.get(), &fileSystem) == 0 &&
      (fileSystem.f_type == PROC_SUPER_MAGIC || fileSystem.f_type == SYSFS_MAGIC))
    throw ConfinedPathError(field, fmt::format("{} is on /proc or /sys", quoted(path)));
  const int status = ::fcntl(fd.get(), F_GETFL);
  if (status >= 0) ::fcntl(fd.get(), F_SETFL, status & ~O_NONBLOCK);
  ConfinedFile file;
  file.fd = std::move(fd);
  file.path = r.resolved;
  file.size = static_cast<uint64_t>(info.st_size);
  return file;
}

std::string readConfined(const fs::path& root, const std::string& path, const std::string& field,
                         uint64_t maxBytes) {
  ConfinedFile file = openConfined(root, path, field);
  return readWhole(file, field, maxBytes);
}

std::string readWhole(ConfinedFile& file, const std::string& field, uint64_t maxBytes) {
  const std::string path = file.path.string();
  if (file.size > maxBytes)
    throw ConfinedPathError(field, fmt::format("{} is {} bytes, more than the limit of {}",
                                               quoted(path), file.size, maxBytes));
  std::string bytes;
  bytes.resize(static_cast<size_t>(file.size));
  size_t done = 0;
  while (true) {
    if (done == bytes.size()) {
      // The file may have grown since fstat; read on in steps up to the limit.
      if (bytes.size() >= maxBytes && maxBytes != UINT64_MAX) {
        char probe;
        const ssize_t n = ::read(file.fd.get(), &probe, 1);
        if (n > 0)
          throw ConfinedPathError(
              field, fmt::format("{} is more than the limit of {} bytes", quoted(path), maxBytes));
        break;
      }
      bytes.resize(bytes.size() + 65536);
    }
    const ssize_t n = ::read(file.fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ConfinedPathError(field,
                              fmt::format("reading {}: {}", quoted(path), std::strerror(errno)));
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  bytes.resize(done);
  if (done > maxBytes)
    throw ConfinedPathError(
        field, fmt::format("{} is more than the limit of {} bytes", quoted(path), maxBytes));
  return bytes;
}

fs::path confinedOutputPath(const fs::path& root, const std::string& path,
                            const std::string& field) {
  std::error_code ignored;  // a root that cannot be made is reported by resolve()
  if (!root.empty()) fs::create_directories(root, ignored);
  const Resolution r = resolve(root, path, field);
  if (r.resolved == r.root)
    throw ConfinedPathError(field,
                            fmt::format("{} names the root directory, not a file", quoted(path)));
  const fs::path relative = r.resolved.lexically_relative(r.root);
  UniqueFd directory = openRoot(r.root, field);
  for (const auto& part : relative.parent_path()) {
    const std::string name = part.string();
    if (::mkdirat(directory.get(), name.c_str(), 0777) != 0 && errno != EEXIST)
      throw ConfinedPathError(field, fmt::format("cannot create the directory of {}: {}",
                                                 quoted(path), std::strerror(errno)));
    const uint64_t flags = O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC;
    UniqueFd next(openBeneath(directory.get(), name, flags));
    if (!next && errno == ENOSYS)
      next = UniqueFd(::openat(directory.get(), name.c_str(), static_cast<int>(flags)));
    if (!next) throw ConfinedPathError(field, openError(path, errno == ENOTDIR ? ENOTDIR : errno));
    directory = std::move(next);
  }
  struct stat info {};
  if (::fstatat(directory.get(), relative.filename().c_str(), &info, AT_SYMLINK_NOFOLLOW) == 0 &&
      !S_ISREG(info.st_mode))
    throw ConfinedPathError(field, fmt::format("{} exists and is {}, not a regular file",
                                               quoted(path), typeName(info.st_mode)));
  return r.resolved;
}

}  // namespace tessera
