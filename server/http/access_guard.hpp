#pragma once
// Who may use this server (README "Security"): a request is served only when
//  - its Host is one of the server's own names (stops DNS rebinding: a page on evil.example that
//    re-resolves to 127.0.0.1 still sends Host: evil.example);
//  - a state-changing request (POST, PATCH, DELETE) or a WebSocket upgrade that carries an Origin
//    comes from one of those names too (stops other websites in the user's browser, which send
//    simple requests without a preflight and apply no CORS to WebSockets);
//  - with a token configured, it carries the token: `Authorization: Bearer T`, or the cookie that
//    `GET /?token=T` sets (stops other people on the network). /api/health needs none.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api_error.hpp"
#include "httplib_include.hpp"

namespace quadlab::server {

struct AccessConfig {
  // Further names of this server, "NAME" (any port) or "NAME:PORT": a proxy's public name.
  std::vector<std::string> allow_hosts;
  std::string token;  // empty: no token is asked for
};

inline constexpr std::string_view kTokenCookie = "quadlab_token";

class AccessGuard {
 public:
  explicit AccessGuard(AccessConfig config);

  // The address and port the server is bound to: with the loopback names, its own names. A
  // wildcard address (0.0.0.0, ::) adds the machine's host name and interface addresses.
  void listening_on(const std::string& host, int port);

  // The error for a request that may not be served (403 Host or Origin, 401 token); none if it may.
  std::optional<ApiError> refusal(const httplib::Request& req) const;

  // GET /?token=T with the right token: sets the cookie and redirects to / (true: answered).
  bool log_in(const httplib::Request& req, httplib::Response& res) const;

  bool needs_token() const { return !config_.token.empty(); }

 private:
  struct Name {
    std::string host;  // lower case; IPv6 in brackets
    int port = 0;      // 0: any
  };

  bool own_authority(std::string_view authority, int default_port) const;
  bool has_token(const httplib::Request& req) const;

  AccessConfig config_;
  std::vector<Name> names_;
};

// Is `authority` ("host", "host:port", "[v6]:port") a valid one? Splits it into lower-case host and
// port (default_port when none is written).
bool split_authority(std::string_view authority, int default_port, std::string& host, int& port);

// Is `host` an address that binds every interface (empty, 0.0.0.0, ::)?
bool is_wildcard_host(std::string_view host);

// Is `host` a loopback address or name (127.0.0.0/8, ::1, localhost)?
bool is_loopback_host(std::string_view host);

}  // namespace quadlab::server
