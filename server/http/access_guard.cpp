#include "access_guard.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>

namespace quadlab::server {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "::1" → "[::1]": the form a Host header writes an IPv6 address in.
std::string host_form(std::string_view address) {
  const std::string h = lower(address);
  return h.find(':') != std::string::npos && h.front() != '[' ? "[" + h + "]" : h;
}

// The machine's own names, for a server bound to every interface.
std::vector<std::string> machine_names() {
  std::vector<std::string> names;
  char hostname[256] = {};
  if (::gethostname(hostname, sizeof hostname - 1) == 0 && hostname[0] != '\0') names.push_back(lower(hostname));
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return names;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr) continue;
    char text[INET6_ADDRSTRLEN] = {};
    const int family = a->ifa_addr->sa_family;
    const void* address = family == AF_INET    ? static_cast<const void*>(&reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr)
                          : family == AF_INET6 ? static_cast<const void*>(&reinterpret_cast<const sockaddr_in6*>(a->ifa_addr)->sin6_addr)
                                               : nullptr;
    if (address != nullptr && ::inet_ntop(family, address, text, sizeof text) != nullptr) names.push_back(host_form(text));
  }
  ::freeifaddrs(list);
  return names;
}

// Equal, in a time that does not depend on where `given` first differs from `secret`.
bool same_secret(std::string_view given, std::string_view secret) {
  unsigned char diff = given.size() == secret.size() ? 0 : 1;
  for (std::size_t i = 0; i < secret.size(); ++i)
    diff |= static_cast<unsigned char>((i < given.size() ? given[i] : 0) ^ secret[i]);
  return diff == 0;
}

// The value of cookie `name` in a Cookie header ("a=1; quadlab_token=T"), if there.
std::optional<std::string_view> cookie_value(std::string_view header, std::string_view name) {
  while (!header.empty()) {
    const std::size_t end = header.find(';');
    const std::string_view pair = trimmed(header.substr(0, end));
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == name) return pair.substr(eq + 1);
    header = end == std::string_view::npos ? std::string_view() : header.substr(end + 1);
  }
  return std::nullopt;
}

bool changes_state(const httplib::Request& req) {
  return req.method == "POST" || req.method == "PATCH" || req.method == "DELETE" || req.method == "PUT";
}

bool is_upgrade(const httplib::Request& req) {
  return lower(req.get_header_value("Upgrade")).find("websocket") != std::string::npos;
}

bool is_login(const httplib::Request& req) {
  return (req.method == "GET" || req.method == "HEAD") && req.path == "/" && req.has_param("token");
}

ApiError forbidden(std::string field, std::string message) {
  return ApiError(ErrorCode::forbidden, std::move(message), std::move(field));
}

}  // namespace

bool split_authority(std::string_view authority, int default_port, std::string& host, int& port) {
  std::string_view name = authority, port_text;
  if (!authority.empty() && authority.front() == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string_view::npos) return false;
    name = authority.substr(0, close + 1);
    const std::string_view rest = authority.substr(close + 1);
    if (!rest.empty() && rest.front() != ':') return false;
    if (!rest.empty()) port_text = rest.substr(1);
  } else if (const std::size_t colon = authority.rfind(':'); colon != std::string_view::npos) {
    if (authority.find(':') != colon) return false;  // an IPv6 address must be in brackets
    name = authority.substr(0, colon);
    port_text = authority.substr(colon + 1);
  }
  if (name.empty() || name.find_first_of(" \t/@?#\\") != std::string_view::npos) return false;
  port = default_port;
  if (authority.find(':', name.size()) != std::string_view::npos) {
    if (port_text.empty() || port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string_view::npos)
      return false;
    port = std::stoi(std::string(port_text));
    if (port < 1 || port > 65535) return false;
  }
  host = lower(name);
  return true;
}

bool is_wildcard_host(std::string_view host) { return host.empty() || host == "0.0.0.0" || host == "::" || host == "[::]"; }

bool is_loopback_host(std::string_view host) {
  const std::string h = lower(host);
  return h == "localhost" || h == "::1" || h == "[::1]" || h.rfind("127.", 0) == 0;
}

AccessGuard::AccessGuard(AccessConfig config) : config_(std::move(config)) {
  for (const std::string& entry : config_.allow_hosts) {
    if (entry.empty()) continue;
    Name n;
    const bool has_port = entry.find(':', entry.front() == '[' ? entry.find(']') : 0) != std::string::npos;
    if (!split_authority(entry, 0, n.host, n.port)) continue;  // the CLI refuses these first
    if (!has_port) n.port = 0;
    names_.push_back(n);
  }
}

void AccessGuard::listening_on(const std::string& host, int port) {
  for (const char* name : {"127.0.0.1", "localhost", "[::1]"}) names_.push_back({name, port});
  if (is_wildcard_host(host)) {
    for (std::string& name : machine_names()) names_.push_back({std::move(name), port});
  } else {
    names_.push_back({host_form(host), port});
  }
}

bool AccessGuard::own_authority(std::string_view authority, int default_port) const {
  std::string host;
  int port = 0;
  if (!split_authority(authority, default_port, host, port)) return false;
  return std::any_of(names_.begin(), names_.end(),
                     [&](const Name& n) { return n.host == host && (n.port == 0 || n.port == port); });
}

bool AccessGuard::has_token(const httplib::Request& req) const {
  const std::string authorization = req.get_header_value("Authorization");
  if (lower(authorization.substr(0, 7)) == "bearer ") return same_secret(trimmed(std::string_view(authorization).substr(7)), config_.token);
  if (is_login(req)) return same_secret(req.get_param_value("token"), config_.token);
  const std::string cookies = req.get_header_value("Cookie");  // cookie_value points into it
  const auto cookie = cookie_value(cookies, kTokenCookie);
  return cookie && same_secret(*cookie, config_.token);
}

std::optional<ApiError> AccessGuard::refusal(const httplib::Request& req) const {
  const std::string host = req.get_header_value("Host");
  if (req.get_header_value_count("Host") != 1 || !own_authority(host, 80))
    return forbidden("Host", host.empty() ? "a request needs a Host header"
                                          : "Host " + host + " is not a name of this server (quadlab serve --allow-host NAME)");
  if ((changes_state(req) || is_upgrade(req)) && req.has_header("Origin")) {
    const std::string origin = lower(req.get_header_value("Origin"));
    const bool https = origin.rfind("https://", 0) == 0;
    const bool own = (https || origin.rfind("http://", 0) == 0) &&
                     own_authority(std::string_view(origin).substr(https ? 8 : 7), https ? 443 : 80);
    if (!own) return forbidden("Origin", "requests from the page at " + req.get_header_value("Origin") + " are not served");
  }
  if (needs_token() && req.path != "/api/health" && !has_token(req))
    return ApiError(ErrorCode::unauthorized,
                    "this server needs its token: open the URL that quadlab serve printed (/?token=...), or send "
                    "Authorization: Bearer TOKEN",
                    "Authorization");
  return std::nullopt;
}

bool AccessGuard::log_in(const httplib::Request& req, httplib::Response& res) const {
  if (!needs_token() || !is_login(req) || !same_secret(req.get_param_value("token"), config_.token)) return false;
  // HttpOnly: no script reads it; SameSite=Strict: no other site's page sends it.
  res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + config_.token + "; HttpOnly; SameSite=Strict; Path=/");
  res.set_header("Cache-Control", "no-store");
  res.set_redirect("/", 303);  // the token leaves the address bar and the history
  return true;
}

}  // namespace quadlab::server
