#pragma once
// The waiting room: one thread and an epoll set holding every connection that is not being
// served: idle between requests, still sending its head (or a small body), or lingering after a
// refusal. A connection leaves it for a worker only when its request is all there, so slow and
// silent clients cost a socket and a buffer, never a worker thread.
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "connection.hpp"

namespace quadlab::server {

class WaitingRoom {
 public:
  using Dispatch = std::function<void(std::shared_ptr<Connection>)>;

  // `serve` hands a connection whose request is ready to a worker.
  WaitingRoom(const ConnectionLimits& limits, Dispatch serve);
  ~WaitingRoom();  // stop()
  WaitingRoom(const WaitingRoom&) = delete;
  WaitingRoom& operator=(const WaitingRoom&) = delete;

  // Thread-safe. After stop() the connection is closed at once.
  void park(std::shared_ptr<Connection> c);
  // Closes every waiting connection and ends the thread; idempotent.
  void stop();

 private:
  void loop();
  void admit_inbox();
  void on_readable(int fd);
  void sweep_deadlines();
  // Decides what a waiting connection does next: stay, go to a worker, be refused, be closed.
  void decide(const std::shared_ptr<Connection>& c);
  void refuse(const std::shared_ptr<Connection>& c, const std::string& response);
  void remove(int fd);

  const ConnectionLimits& limits_;
  Dispatch serve_;
  int epoll_ = -1;
  int wake_ = -1;  // eventfd: park() and stop() wake the loop
  std::mutex mutex_;
  std::vector<std::shared_ptr<Connection>> inbox_;
  bool stopped_ = false;
  std::atomic<bool> stop_flag_{false};
  std::unordered_map<int, std::shared_ptr<Connection>> waiting_;  // the loop thread's alone
  std::size_t buffered_ = 0;  // bytes read ahead in waiting_, against limits_.read_ahead_budget
  std::thread thread_;
};

}  // namespace quadlab::server
