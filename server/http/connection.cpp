#include "connection.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>

namespace quadlab::server {

namespace {

constexpr auto kPollSlice = std::chrono::milliseconds(100);  // how often a wait looks at `stop`

bool starts_with_nocase(std::string_view line, std::string_view prefix) {
  return line.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), line.begin(),
                    [](char want, char have) { return std::tolower(static_cast<unsigned char>(have)) == want; });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The body to read ahead for this head; 0 when there is none or it is not ours to wait for.
std::size_t read_ahead_body(std::string_view head, const ConnectionLimits& limits) {
  std::size_t length = 0;
  for (std::size_t start = head.find('\n') + 1; start < head.size();) {
    const std::size_t end = head.find('\n', start);
    const std::string_view line = head.substr(start, end - start);
    start = end + 1;
    if (starts_with_nocase(line, "transfer-encoding:") || starts_with_nocase(line, "expect:")) return 0;
    if (starts_with_nocase(line, "content-length:")) {
      const std::string_view value = trim(line.substr(15));
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), length);
      if (ec != std::errc() || ptr != value.data() + value.size()) return 0;  // httplib's 400 to give
    }
  }
  return length <= limits.max_read_ahead_body ? length : 0;
}

bool wait_for(int fd, short events, ConnectionClock::time_point deadline, const std::atomic<bool>& stop) {
  for (;;) {
    const auto now = ConnectionClock::now();
    if (now >= deadline || stop.load()) return false;
    const auto slice = std::min<ConnectionClock::duration>(deadline - now, kPollSlice);
    pollfd p{fd, events, 0};
    const int ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(slice).count());
    const int n = ::poll(&p, 1, ms);
    if (n > 0) return true;  // ready, or an error the next call reports
    if (n < 0 && errno != EINTR) return false;
  }
}

}  // namespace

RequestHead scan_head(std::string_view data, const ConnectionLimits& limits) {
  RequestHead head;
  std::size_t end = std::string_view::npos;
  if (data.rfind("\r\n", 0) == 0)
    end = 2;  // an empty request line: httplib answers 400
  else if (const std::size_t blank = data.find("\n\r\n"); blank != std::string_view::npos)
    end = blank + 3;
  if (end == std::string_view::npos) {
    if (data.size() > limits.max_head_bytes) head.state = RequestHead::State::too_large;
    return head;
  }
  if (end > limits.max_head_bytes) {
    head.state = RequestHead::State::too_large;
    return head;
  }
  head.head_bytes = end;
  const std::string_view text = data.substr(0, end);
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  if (lines > limits.max_headers + 2) {  // the request line and the blank line are not headers
    head.state = RequestHead::State::too_many_headers;
    return head;
  }
  head.body_bytes = read_ahead_body(text, limits);
  head.state = RequestHead::State::ready;
  return head;
}

Connection::Connection(int fd, std::atomic<std::size_t>* open, const ConnectionLimits& limits)
    : fd_(fd), open_(open), limits_(limits) {
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  const int yes = 1;  // a response goes out in two writes (head, body): send each at once
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    char ip[INET6_ADDRSTRLEN] = {};
    if (addr.ss_family == AF_INET) {
      const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
      ::inet_ntop(AF_INET, &a->sin_addr, ip, sizeof ip);
      peer_port_ = ntohs(a->sin_port);
    } else if (addr.ss_family == AF_INET6) {
      const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
      ::inet_ntop(AF_INET6, &a->sin6_addr, ip, sizeof ip);
      peer_port_ = ntohs(a->sin6_port);
    }
    peer_ip_ = ip;
  }
  deadline_ = ConnectionClock::now() + limits_.keep_alive_timeout;
}

Connection::~Connection() {
  ::shutdown(fd_, SHUT_RDWR);
  ::close(fd_);
  if (open_ != nullptr) open_->fetch_sub(1);
}

void Connection::started_now() {
  if (request_started_) return;
  request_started_ = true;
  deadline_ = ConnectionClock::now() + limits_.request_timeout;
}

bool Connection::read_available(std::size_t max_buffered) {
  if (pos_ == buf_.size()) {  // all consumed: a long body is streamed through, never kept whole
    buf_.clear();
    pos_ = 0;
  }
  char chunk[16 * 1024];
  while (!eof_ && (lingering_ || unread().size() < max_buffered)) {
    const std::size_t want = lingering_ ? sizeof chunk : std::min(sizeof chunk, max_buffered - unread().size());
    const ssize_t n = ::recv(fd_, chunk, want, 0);
    if (n > 0) {
      if (!lingering_) {
        buf_.append(chunk, static_cast<std::size_t>(n));
        started_now();
      }
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    eof_ = true;  // end of stream, or a reset
  }
  return !eof_;
}

bool Connection::wait_readable(const std::atomic<bool>& stop) const { return wait_for(fd_, POLLIN, deadline_, stop); }

bool Connection::wait_writable(const std::atomic<bool>& stop) const {
  return wait_for(fd_, POLLOUT, ConnectionClock::now() + limits_.write_timeout, stop);
}

void Connection::next_request() {
  buf_.erase(0, pos_);
  pos_ = 0;
  ++served_;
  close_after = false;
  request_started_ = false;
  deadline_ = ConnectionClock::now() + limits_.keep_alive_timeout;
  if (!buf_.empty()) started_now();  // a pipelined request, already (partly) here
}

bool Connection::send_all(std::string_view bytes, const std::atomic<bool>& stop) {
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_writable(stop)) return false;
    } else {
      return false;
    }
  }
  return true;
}

bool Connection::send_now(std::string_view bytes) {
  const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  return n == static_cast<ssize_t>(bytes.size());
}

void Connection::begin_linger() {
  // Half-close: the client reads the response to its end. Closing with its unread body still in
  // our buffer would send a reset that can destroy the response before the client reads it.
  ::shutdown(fd_, SHUT_WR);
  lingering_ = true;
  buf_.clear();
  pos_ = 0;
  deadline_ = ConnectionClock::now() + limits_.linger;
}

std::string error_response(ErrorCode code, std::string_view reason, std::string_view message) {
  const int status = error_status(code).status;
  std::string body = "{\"error\":{\"code\":\"";
  body += name_of(code);
  body += "\",\"message\":\"";
  body += message;  // our own constant text: nothing to escape
  body += "\",\"field\":null}}";
  std::string out = "HTTP/1.1 " + std::to_string(status) + " ";
  out += reason;
  out += "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\n\r\n";
  return out + body;
}

}  // namespace quadlab::server
