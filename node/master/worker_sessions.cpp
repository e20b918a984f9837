#include "node/master/worker_sessions.h"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "scheduler/secure_random.h"

namespace tessera::node {
namespace {

constexpr size_t kSecretBytes = 32;

std::runtime_error failure(const std::filesystem::path& file, const std::string& what) {
  return std::runtime_error("worker session secret " + file.string() + ": " + what);
}

// Empty when the file does not exist.
std::string readSecret(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    if (errno == ENOENT) return {};
    throw failure(file, std::string("cannot open: ") + std::strerror(errno));
  }
  std::string secret(kSecretBytes + 1, '\0');
  const ssize_t n = ::read(fd, secret.data(), secret.size());
  struct stat info {};
  const bool regular = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
  ::close(fd);
  if (!regular) throw failure(file, "not a regular file");
  if ((info.st_mode & 077) != 0) throw failure(file, "readable by others (its mode must be 0600)");
  if (n != static_cast<ssize_t>(kSecretBytes))
    throw failure(file, "damaged (expected " + std::to_string(kSecretBytes) +
                            " bytes); remove it to make a new one (workers then register again)");
  secret.resize(kSecretBytes);
  return secret;
}

std::string createSecret(const std::filesystem::path& file) {
  const std::string secret = scheduler::secureRandomBytes(kSecretBytes);
  const std::filesystem::path temporary = file.string() + ".new-" + scheduler::secureRandomHex(8);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw failure(temporary, std::string("cannot create: ") + std::strerror(errno));
  const bool written =
      ::write(fd, secret.data(), secret.size()) == static_cast<ssize_t>(secret.size()) &&
      ::fsync(fd) == 0;
  const int writeError = errno;
  ::close(fd);
  if (!written) {
    ::unlink(temporary.c_str());
    throw failure(temporary, std::string("cannot write: ") + std::strerror(writeError));
  }
  // link(2) refuses to replace: if another process made the file meanwhile, that one is used.
  const bool linked = ::link(temporary.c_str(), file.c_str()) == 0;
  const int linkError = errno;
  ::unlink(temporary.c_str());
  if (!linked && linkError != EEXIST)
    throw failure(file, std::string("cannot create: ") + std::strerror(linkError));
  return readSecret(file);
}

}  // namespace

WorkerSessions::WorkerSessions(const std::filesystem::path& secretFile) {
  if (secretFile.empty()) {
    secret_ = scheduler::secureRandomBytes(kSecretBytes);
    return;
  }
  std::filesystem::create_directories(secretFile.parent_path());
  secret_ = readSecret(secretFile);
  if (secret_.empty()) secret_ = createSecret(secretFile);
}

std::string WorkerSessions::keyOf(const std::string& workerId) const {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!HMAC(EVP_sha256(), secret_.data(), static_cast<int>(secret_.size()),
            reinterpret_cast<const unsigned char*>(workerId.data()), workerId.size(), digest,
            &length))
    throw std::runtime_error("HMAC-SHA256 failed");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

bool WorkerSessions::valid(const std::string& workerId, const std::string& key) const {
  if (workerId.empty()) return false;
  const std::string expected = keyOf(workerId);
  return key.size() == expected.size() &&
         CRYPTO_memcmp(key.data(), expected.data(), key.size()) == 0;
}

}  // namespace tessera::node
