// The session registry: the limit (a slot is reserved before the initial solve, so concurrent
// POSTs cannot overshoot it), ids, and the reaper of sessions nobody watches or commands.
#include "session_manager.hpp"

#include <vector>

#include "random_id.hpp"
#include "session.hpp"

namespace quadlab::server {

SessionManager::SessionManager(SessionConfig config) : config_(config) {
  reaper_ = std::thread([this] { reap_loop(); });
}

SessionManager::~SessionManager() {
  std::map<std::string, std::shared_ptr<Session>> sessions;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    sessions.swap(sessions_);
  }
  wake_.notify_all();
  reaper_.join();
  for (auto& [id, session] : sessions) session->stop();
}

std::size_t SessionManager::size() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

std::shared_ptr<Session> SessionManager::create(const Spec& spec, double speed) {
  {
    std::lock_guard lock(mutex_);
    if (sessions_.size() + reserved_ >= config_.max_sessions) return nullptr;
    ++reserved_;
  }
  std::shared_ptr<FlightPlan> initial;
  try {
    // The first plan is solved before the session exists: there is nothing to fly without it.
    initial = plan_flight(std::make_shared<const Spec>(spec), 0, 0, spec.initial_state, 0);
  } catch (...) {
    std::lock_guard lock(mutex_);
    --reserved_;
    throw;
  }
  std::lock_guard lock(mutex_);
  --reserved_;
  const std::string id = random_id('s');
  auto session = std::make_shared<Session>(id, spec, speed, std::move(initial), config_.session);
  sessions_.emplace(id, session);
  return session;
}

std::shared_ptr<Session> SessionManager::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

bool SessionManager::erase(const std::string& id) {
  std::shared_ptr<Session> session;
  {
    std::lock_guard lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return false;
    session = std::move(it->second);
    sessions_.erase(it);
  }
  session->stop();  // joins its threads: outside the registry lock
  return true;
}

void SessionManager::reap_loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, config_.reap_interval, [&] { return stopping_; });
    if (stopping_) return;
    const auto now = SessionClock::now();
    std::vector<std::shared_ptr<Session>> idle;
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      const Session& s = *it->second;
      if (s.streams() == 0 && now - s.last_activity() > config_.idle_timeout) {
        idle.push_back(std::move(it->second));
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
    lock.unlock();
    for (auto& s : idle) s->stop();
    lock.lock();
  }
}

}  // namespace quadlab::server
