#pragma once
// A loopback connection the test drives byte by byte and keeps open as long as it likes: for
// clients that misbehave (slow, silent, smuggling a request in a body) and for counting what the
// server really sends and when it closes.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>

namespace quadlab::test {

class RawSocket {
 public:
  explicit RawSocket(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool connected() const { return connected_; }

  bool send(const std::string& bytes) {
    for (std::size_t sent = 0; sent < bytes.size();) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }

  // Reads until the server closes the connection (true) or `timeout` passes (false); what came
  // is in received().
  bool read_until_closed(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (Read r; (r = read_some(deadline)) != Read::timeout;)
      if (r == Read::closed) return true;
    return false;
  }

  // Reads until `text` has arrived (true) or `timeout` passes or the server closes (false).
  bool read_until(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (received_.find(text) == std::string::npos)
      if (read_some(deadline) != Read::data) return false;
    return true;
  }

  const std::string& received() const { return received_; }

  // How many responses (status lines) have arrived.
  int responses() const {
    int n = 0;
    for (std::size_t at = received_.find("HTTP/1.1 "); at != std::string::npos; at = received_.find("HTTP/1.1 ", at + 1))
      ++n;
    return n;
  }
  // The status of the first response; 0 when none came.
  int status() const { return received_.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(received_.substr(9, 3)) : 0; }

 private:
  enum class Read { data, closed, timeout };

  // One recv, waiting at most until `deadline`.
  Read read_some(std::chrono::steady_clock::time_point deadline) {
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return Read::timeout;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[8192];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return Read::closed;  // closed (or reset)
      received_.append(buf, static_cast<std::size_t>(n));
      return Read::data;
    }
  }

  int fd_;
  bool connected_ = false;
  std::string received_;
};

}  // namespace quadlab::test
