#pragma once
// Sends bytes exactly as written over a plain socket and reads the whole response: for requests
// an HTTP client library would normalise (encoded dot segments, odd methods, chunked bodies).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <string>

#include "test_token.hpp"

namespace quadlab::test {

struct RawResponse {
  int status = 0;  // 0: no status line came back
  std::string head;
  std::string body;  // every byte after the head's blank line, up to the close
  bool closed = false;  // the server closed the connection (rather than the read timing out)
  std::chrono::milliseconds elapsed{0};     // from connect to close or timeout
  std::chrono::milliseconds first_byte{-1};  // from connect to the first byte of the answer; -1: none
};

// Reads until the server closes the connection or `read_timeout` passes without a byte.
inline RawResponse raw_request(int port, const std::string& request, int read_timeout_s = 10) {
  RawResponse out;
  const auto t0 = std::chrono::steady_clock::now();
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return out;
  timeval timeout{read_timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    for (std::size_t sent = 0; sent < request.size();) {
      const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    std::string response;
    char buf[8192];
    ssize_t n;
    while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) {
      if (response.empty())
        out.first_byte = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
      response.append(buf, static_cast<std::size_t>(n));
    }
    out.closed = n == 0;
    const std::size_t split = response.find("\r\n\r\n");
    out.head = response.substr(0, split);
    out.body = split == std::string::npos ? "" : response.substr(split + 4);
    if (response.rfind("HTTP/1.1 ", 0) == 0) out.status = std::stoi(response.substr(9, 3));
  }
  ::close(fd);
  out.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  return out;
}

// A GET of `target` as sent, on a connection closed after the answer.
inline RawResponse raw_get(int port, const std::string& target) {
  return raw_request(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n" + test_auth() + "Connection: close\r\n\r\n");
}

// A HEAD of `target`: what the server sends, byte for byte, up to its close. A client library
// would stop after the head whatever followed; this sees a body if one is sent.
inline RawResponse raw_head(int port, const std::string& target) {
  return raw_request(port, "HEAD " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n" + test_auth() + "Connection: close\r\n\r\n");
}

// The value of header `name` in a raw head ("" when absent); names compare case-insensitively.
inline std::string raw_header(const RawResponse& res, std::string name) {
  const auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string head = lower(res.head);
  name = "\r\n" + lower(name) + ":";
  const std::size_t at = head.find(name);
  if (at == std::string::npos) return "";
  std::size_t from = at + name.size();
  while (from < res.head.size() && res.head[from] == ' ') ++from;
  return res.head.substr(from, res.head.find("\r\n", from) - from);
}

}  // namespace quadlab::test
