#pragma once
// Equality of a secret (a token, a session id, a CSRF token) that does not stop at the first
// difference, so the time an answer takes does not reveal how much of a guess was right.
#include <string_view>

namespace tessera::node {

inline bool sameSecret(std::string_view given, std::string_view expected) {
  if (given.size() != expected.size()) return false;
  unsigned char difference = 0;
  for (size_t i = 0; i < given.size(); ++i)
    difference |= static_cast<unsigned char>(given[i] ^ expected[i]);
  return difference == 0;
}

}  // namespace tessera::node
