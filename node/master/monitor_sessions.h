#pragma once
// Browser sessions of the web monitor: a person signs in once with the client token and gets a
// random session id (an HttpOnly, SameSite=Strict cookie) and a per-session CSRF token that every
// form carries. Both are 128 random bits; sessions end after `lifetimeMs` and the oldest is
// dropped beyond `maxSessions`, so a flood of sign-ins cannot grow memory.
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace tessera::node {

class MonitorSessions {
 public:
  struct Session {
    std::string id;
    std::string csrfToken;
    int64_t expiresMs = 0;
  };

  explicit MonitorSessions(int64_t lifetimeMs = 12LL * 3600 * 1000, size_t maxSessions = 1000)
      : lifetimeMs_(lifetimeMs), maxSessions_(maxSessions) {}

  Session create(int64_t nowMs);
  // The session of this id if it has not expired.
  std::optional<Session> find(const std::string& id, int64_t nowMs) const;
  void end(const std::string& id);

 private:
  const int64_t lifetimeMs_;
  const size_t maxSessions_;
  mutable std::mutex mutex_;
  std::map<std::string, Session> sessions_;
};

}  // namespace tessera::node
