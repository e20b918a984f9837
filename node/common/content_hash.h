#pragma once
// Scenes and assets travel to workers by content hash, so a worker fetches each blob once and
// a changed file can never be mistaken for a cached one.
#include <memory>
#include <string>
#include <string_view>

namespace tessera::node {

// Lower-case hex SHA-256 of `bytes`.
std::string contentHash(std::string_view bytes);

// The same hash fed piece by piece, so a large file is hashed without holding it in memory.
class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;
  void update(std::string_view bytes);
  // The hex digest of everything fed; the hasher is spent afterwards.
  std::string finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace tessera::node
