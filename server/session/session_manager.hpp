#pragma once
// The registry of live sessions: creates them under a limit, finds them by id, and reaps the ones
// nobody watches or commands (docs/API.md, "Live sessions").
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "quadlab/spec.hpp"
#include "session_types.hpp"

namespace quadlab::server {

class Session;

struct SessionConfig {
  std::size_t max_sessions = 32;            // past this create() refuses (503 + Retry-After over HTTP)
  std::chrono::seconds idle_timeout{300};   // no open stream and no command for this long → reaped
  std::chrono::milliseconds reap_interval{1000};  // how often the reaper looks; tests shorten it
  SessionSettings session;                  // each session's buffers: stream ring, notes, recording
};

class SessionManager {
 public:
  explicit SessionManager(SessionConfig config);
  ~SessionManager();  // stops every session and the reaper
  SessionManager(const SessionManager&) = delete;
  SessionManager& operator=(const SessionManager&) = delete;

  std::size_t size() const;
  const SessionConfig& config() const { return config_; }

  // Starts a session flying `spec` at `speed` (solving its first plan on the calling thread);
  // nullptr when max_sessions are live.
  std::shared_ptr<Session> create(const Spec& spec, double speed);
  // nullptr when unknown (or already reaped).
  std::shared_ptr<Session> find(const std::string& id) const;
  // false when unknown.
  bool erase(const std::string& id);

 private:
  void reap_loop();

  SessionConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::size_t reserved_ = 0;  // slots held by creates still solving their first plan
  std::thread reaper_;
};

}  // namespace quadlab::server
