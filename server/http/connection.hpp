#pragma once
// One client connection, between requests and during one: the socket (non-blocking), the bytes
// read ahead of httplib, and the deadline of what it is waiting for. A worker or the waiting room
// holds it, never both; the last holder's release closes the socket.
//
// The server reads a request's head (and a small body) before a worker takes it, so a client that
// sends slowly, or not at all, holds no worker (docs/API.md, "Limits").
#include <atomic>
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

#include "api_error.hpp"

namespace quadlab::server {

using ConnectionClock = std::chrono::steady_clock;

struct ConnectionLimits {
  std::size_t max_connections = 512;            // open at once; past it: 503 and close
  std::size_t max_head_bytes = 32 * 1024;       // request line and headers
  std::size_t max_headers = 100;
  std::size_t max_request_bytes = 16 << 20;     // head and body read for one request, refused or not
  std::size_t max_read_ahead_body = 1 << 20;    // a body up to this is read before a worker is taken
  std::size_t read_ahead_budget = 64 << 20;     // bytes read ahead over all waiting connections
  std::size_t max_requests_per_connection = 100;
  std::chrono::milliseconds request_timeout{10'000};    // a request's first byte to its last
  std::chrono::milliseconds keep_alive_timeout{5'000};  // idle between two requests
  std::chrono::milliseconds write_timeout{5'000};       // a client that stops reading
  std::chrono::milliseconds linger{1'000};              // dropping what a refused client still sends
};

// What the bytes read so far hold.
struct RequestHead {
  enum class State { incomplete, ready, too_large, too_many_headers };
  State state = State::incomplete;
  std::size_t head_bytes = 0;  // through the blank line
  std::size_t body_bytes = 0;  // Content-Length worth waiting for before a worker takes it (0: none)
};

// Finds the end of the head the way httplib reads it (lines end in "\n"; a line that is only
// "\r\n" ends the head) and the body to read ahead: none for chunked bodies, for a client that
// waits for "100 Continue", or for one over max_read_ahead_body (it gets its 413 from httplib).
RequestHead scan_head(std::string_view data, const ConnectionLimits& limits);

class Connection {
 public:
  // Takes `fd`; `open` counts open connections and is decremented when this one closes.
  Connection(int fd, std::atomic<std::size_t>* open, const ConnectionLimits& limits);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  int fd() const { return fd_; }
  const std::string& peer_ip() const { return peer_ip_; }
  int peer_port() const { return peer_port_; }
  const ConnectionLimits& limits() const { return limits_; }

  // What has been read and not yet consumed.
  std::string_view unread() const { return std::string_view(buf_).substr(pos_); }
  void consume(std::size_t n) { pos_ += n; }
  // Reads what the socket has now, up to `max_buffered` bytes unread. False at end of stream.
  bool read_available(std::size_t max_buffered);
  bool at_eof() const { return eof_; }

  // Waits (until the deadline, or `stop`) for the socket to be readable/writable.
  bool wait_readable(const std::atomic<bool>& stop) const;
  bool wait_writable(const std::atomic<bool>& stop) const;

  // The deadline of what the connection waits for: the rest of a request, or the next one.
  ConnectionClock::time_point deadline() const { return deadline_; }
  bool request_started() const { return request_started_; }
  // After a response: wait for the next request (or time the pipelined one already read).
  void next_request();
  std::size_t requests_served() const { return served_; }

  // Set while a response that says "Connection: close" is written: the connection ends after it.
  bool close_after = false;

  // Writes all of `bytes` before the write timeout; false if the client did not take them.
  bool send_all(std::string_view bytes, const std::atomic<bool>& stop);
  // One try, without waiting: false if the client did not take all of `bytes` at once.
  bool send_now(std::string_view bytes);
  // Stops sending (the client sees the end of the response) and from now on drops what it reads.
  void begin_linger();
  bool lingering() const { return lingering_; }

 private:
  void started_now();

  int fd_;
  std::atomic<std::size_t>* open_;
  const ConnectionLimits& limits_;
  std::string peer_ip_;
  int peer_port_ = 0;
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  bool lingering_ = false;
  bool request_started_ = false;
  std::size_t served_ = 0;
  ConnectionClock::time_point deadline_;
};

// A complete response in the one error shape, for what the connection layer answers itself
// (408, 431, 503) before httplib has seen the request; the status is the code's (kErrorStatuses).
std::string error_response(ErrorCode code, std::string_view reason, std::string_view message);

}  // namespace quadlab::server
