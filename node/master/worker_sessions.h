#pragma once
// Worker identity. RegisterWorker hands out a random worker id and its session key: the
// HMAC-SHA256 of the id under a secret only the master holds (a file in its data directory,
// mode 0600). Every later worker call carries both; the master recomputes the HMAC, so the key
// proves the caller registered as that id. Sessions need no storage and survive a master
// restart, so workers keep their leases across one; holding the worker token alone is not
// enough to act as another worker.
#include <filesystem>
#include <string>

namespace tessera::node {

class WorkerSessions {
 public:
  // Reads the secret from `secretFile`, or creates it (32 random bytes, mode 0600). Throws
  // std::runtime_error naming the file when it is damaged or readable by others. An empty
  // path keeps a new secret in memory only: sessions then end with the process (a throwaway
  // master, which no worker outlives).
  explicit WorkerSessions(const std::filesystem::path& secretFile);

  // The session key of `workerId` (64 hex digits).
  std::string keyOf(const std::string& workerId) const;
  // True when `key` is the session key of `workerId` (compared in constant time).
  bool valid(const std::string& workerId, const std::string& key) const;

 private:
  std::string secret_;
};

}  // namespace tessera::node
