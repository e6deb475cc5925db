#pragma once
// httplib::Server with the connection handling of a server that faces clients it does not trust
// (docs/API.md, "Limits"). httplib 0.11.4 parses and routes; this class owns the sockets:
//  - a worker only ever runs a request whose head (and body up to 1 MiB) has arrived; idle,
//    slow and silent connections wait in one epoll thread (waiting_room.hpp);
//  - a request has a total deadline from its first byte; heads are capped in bytes and headers;
//  - a response that says "Connection: close" really ends the connection, so a body the server
//    did not read is never taken for the next request;
//  - open connections are capped; past the cap a new one is answered 503 and closed.
#include <atomic>
#include <cstddef>
#include <memory>

#include "connection.hpp"
#include "httplib_include.hpp"

namespace quadlab::server {

class ConnectionPool;

class GuardedServer : public httplib::Server {
 public:
  // `threads` workers serve requests and event streams.
  GuardedServer(int threads, ConnectionLimits limits = {});
  ~GuardedServer() override;

  // The access log, called after each response is written (hides httplib's set_logger, which
  // this class uses itself).
  GuardedServer& set_logger(httplib::Logger logger);

  int threads() const { return threads_; }
  const ConnectionLimits& limits() const { return limits_; }
  std::size_t open_connections() const;

  // When the request this thread serves began to be served (for the access log's duration).
  static ConnectionClock::time_point request_started();

  // One request on `c` (already read ahead); false when the connection is to end after it.
  bool serve_one(Connection& c, bool last);

 private:
  bool process_and_close_socket(socket_t sock) override;

  const int threads_;
  const ConnectionLimits limits_;
  httplib::Logger access_log_;
  std::atomic<ConnectionPool*> pool_{nullptr};  // the pool of the running listen(), if any
  friend class ConnectionPool;
};

}  // namespace quadlab::server
