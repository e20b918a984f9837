#include "scheduler/secure_random.h"

#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <pthread.h>

#include <cstring>
#include <mutex>
#include <stdexcept>

namespace tessera::scheduler {
namespace {

void fill(unsigned char* out, size_t bytes) {
  if (bytes > 0 && RAND_bytes(out, static_cast<int>(bytes)) != 1)
    throw std::runtime_error("OpenSSL RAND_bytes failed: no secure random numbers available");
}

// Identifiers are drawn from a buffer that RAND_bytes refills: one call per lease cost more than
// the rest of granting it (each call checks the process id, a system call). A byte is handed out
// once and then cleared; a forked child starts with an empty buffer, so parent and child never
// share identifiers.
class IdentifierBytes {
 public:
  IdentifierBytes() {
    pthread_atfork([] { instance().mutex_.lock(); }, [] { instance().mutex_.unlock(); },
                   [] {
                     IdentifierBytes& pool = instance();
                     OPENSSL_cleanse(pool.buffer_, sizeof pool.buffer_);
                     pool.used_ = sizeof pool.buffer_;
                     pool.mutex_.unlock();
                   });
  }
  static IdentifierBytes& instance() {
    static IdentifierBytes pool;
    return pool;
  }
  void take(unsigned char* out, size_t bytes) {
    if (bytes > sizeof buffer_ / 4) return fill(out, bytes);
    std::lock_guard lock(mutex_);
    if (used_ + bytes > sizeof buffer_) {
      fill(buffer_, sizeof buffer_);
      used_ = 0;
    }
    std::memcpy(out, buffer_ + used_, bytes);
    OPENSSL_cleanse(buffer_ + used_, bytes);
    used_ += bytes;
  }

 private:
  std::mutex mutex_;
  unsigned char buffer_[4096];
  size_t used_ = sizeof buffer_;
};

}  // namespace

std::string secureRandomBytes(size_t bytes) {
  std::string out(bytes, '\0');
  fill(reinterpret_cast<unsigned char*>(out.data()), bytes);
  return out;
}

std::string secureRandomHex(size_t bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string raw(bytes, '\0');
  IdentifierBytes::instance().take(reinterpret_cast<unsigned char*>(raw.data()), bytes);
  std::string hex;
  hex.reserve(2 * bytes);
  for (unsigned char c : raw) {
    hex += kHex[c >> 4];
    hex += kHex[c & 15];
  }
  OPENSSL_cleanse(raw.data(), raw.size());
  return hex;
}

}  // namespace tessera::scheduler
