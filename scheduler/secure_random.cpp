#include "scheduler/secure_random.h"

#include <openssl/rand.h>

#include <stdexcept>

namespace tessera::scheduler {

std::string secureRandomBytes(size_t bytes) {
  std::string out(bytes, '\0');
  if (bytes > 0 &&
      RAND_bytes(reinterpret_cast<unsigned char*>(out.data()), static_cast<int>(bytes)) != 1)
    throw std::runtime_error("OpenSSL RAND_bytes failed: no secure random numbers available");
  return out;
}

std::string secureRandomHex(size_t bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::string raw = secureRandomBytes(bytes);
  std::string hex;
  hex.reserve(2 * bytes);
  for (unsigned char c : raw) {
    hex += kHex[c >> 4];
    hex += kHex[c & 15];
  }
  return hex;
}

}  // namespace tessera::scheduler
