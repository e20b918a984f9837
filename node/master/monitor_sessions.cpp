#include "node/master/monitor_sessions.h"

#include "scheduler/secure_random.h"

namespace tessera::node {

MonitorSessions::Session MonitorSessions::create(int64_t nowMs) {
  Session session{scheduler::secureRandomHex(16), scheduler::secureRandomHex(16),
                  nowMs + lifetimeMs_};
  std::lock_guard lock(mutex_);
  std::erase_if(sessions_, [&](const auto& entry) { return entry.second.expiresMs <= nowMs; });
  while (sessions_.size() >= maxSessions_) {
    auto oldest = sessions_.begin();
    for (auto it = sessions_.begin(); it != sessions_.end(); ++it)
      if (it->second.expiresMs < oldest->second.expiresMs) oldest = it;
    sessions_.erase(oldest);
  }
  sessions_[session.id] = session;
  return session;
}

std::optional<MonitorSessions::Session> MonitorSessions::find(const std::string& id,
                                                              int64_t nowMs) const {
  std::lock_guard lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end() || it->second.expiresMs <= nowMs) return std::nullopt;
  return it->second;
}

void MonitorSessions::end(const std::string& id) {
  std::lock_guard lock(mutex_);
  sessions_.erase(id);
}

}  // namespace tessera::node
