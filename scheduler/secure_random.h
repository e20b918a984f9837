#pragma once
// Unguessable identifiers from OpenSSL's CSPRNG. A lease id is the proof of a lease and a
// worker session key the proof of a registration, so neither may be predictable from others.
#include <cstddef>
#include <string>

namespace tessera::scheduler {

// `bytes` random bytes from RAND_bytes. Throws std::runtime_error when the generator fails
// (never falls back to a weaker one).
std::string secureRandomBytes(size_t bytes);

// Random bytes as lower-case hex (2 * `bytes` characters), for identifiers: drawn from the same
// generator through a buffer that a forked child never inherits.
std::string secureRandomHex(size_t bytes);

}  // namespace tessera::scheduler
