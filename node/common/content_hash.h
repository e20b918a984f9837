#pragma once
// Scenes and assets travel to workers by content hash, so a worker fetches each blob once and
// a changed file can never be mistaken for a cached one.
#include <string>
#include <string_view>

namespace tessera::node {

// Lower-case hex SHA-256 of `bytes`.
std::string contentHash(std::string_view bytes);

}  // namespace tessera::node
