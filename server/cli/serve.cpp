// quadlab serve: bind, announce, serve until SIGINT/SIGTERM, then stop cleanly (the listener
// closes, the workers finish their requests, the sessions stop with the App).
#include <pthread.h>
#include <signal.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "access_guard.hpp"
#include "app.hpp"
#include "cli.hpp"
#include "random_id.hpp"

namespace quadlab::server {

namespace {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

// The token in force: the one given, none, or (binding beyond loopback without --no-token) a new
// one, as Jupyter does. nullopt after an error line for a token that cannot be a cookie's value.
std::optional<std::string> token_in_force(const ServeOptions& o) {
  if (o.token.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~") != std::string::npos ||
      o.token.size() > 256) {
    std::fprintf(stderr, "error: --token: use at most 256 letters, digits and - . _ ~\n");
    return std::nullopt;
  }
  if (!o.token.empty() || o.no_token || is_loopback_host(o.host)) return o.token;
  std::fprintf(stderr, "note: %s is not a loopback address, so a token is required (given with the URL below; --no-token to serve without)\n",
               o.host.c_str());
  return random_hex(16);
}

bool valid_allow_hosts(const ServeOptions& o) {
  for (const std::string& name : o.allow_hosts) {
    std::string host;
    int port = 0;
    if (!split_authority(name, 80, host, port)) {
      std::fprintf(stderr, "error: --allow-host: not a NAME or NAME:PORT: %s\n", name.c_str());
      return false;
    }
  }
  return true;
}

// The address to open: the host name for a wildcard bind, IPv6 in brackets; the token as a query.
std::string serving_url(const std::string& host, int port, const std::string& token) {
  std::string name = host;
  if (is_wildcard_host(host)) {
    char hostname[256] = {};
    name = ::gethostname(hostname, sizeof hostname - 1) == 0 && hostname[0] != '\0' ? hostname : "127.0.0.1";
  } else if (host.find(':') != std::string::npos && host.front() != '[') {
    name = "[" + host + "]";
  }
  return "http://" + name + ":" + std::to_string(port) + "/" + (token.empty() ? "" : "?token=" + token);
}

AppConfig app_config(const ServeOptions& o, std::string token) {
  AppConfig config;
  config.web_root = o.web_root;
  config.access.allow_hosts = o.allow_hosts;
  config.access.token = std::move(token);
  config.sessions.max_sessions = static_cast<std::size_t>(o.max_sessions);
  config.threads = o.threads;
  config.sweep_dir = o.sweep_dir;
  return config;
}

}  // namespace

int serve_command(const ServeOptions& o) {
  // Blocked here, before any thread starts, so every thread inherits the mask and only the
  // waiter below receives the signals: stop() then runs on an ordinary thread, not in a handler.
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  if (!o.sweep_dir.empty() && !std::filesystem::is_directory(o.sweep_dir)) {
    std::fprintf(stderr, "error: --sweep-dir: not a folder: %s\n", o.sweep_dir.c_str());
    return kExitBadInput;
  }
  const std::optional<std::string> token = token_in_force(o);
  if (!token || !valid_allow_hosts(o)) return kExitBadInput;
  std::unique_ptr<App> made;
  try {
    made = std::make_unique<App>(app_config(o, *token));
  } catch (const std::filesystem::filesystem_error& e) {  // the sweep rows folder
    std::fprintf(stderr, "error: --sweep-dir: cannot make the rows folder: %s\n", e.code().message().c_str());
    return kExitBadInput;
  }
  App& app = *made;
  const int port = app.bind(o.host, o.port);
  if (port <= 0) {
    std::fprintf(stderr, "error: --port: cannot listen on %s:%d\n", o.host.c_str(), o.port);
    return 1;
  }
  if (!std::filesystem::is_directory(o.web_root)) {
    const bool relative = std::filesystem::path(o.web_root).is_relative();
    std::fprintf(stderr, "note: no web app at %s%s (the API works; build it with: cd web && npm ci && npm run build)\n",
                 o.web_root.c_str(), relative ? " (relative to the working folder)" : "");
  }

  std::atomic<bool> done{false};
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    if (!done) std::fprintf(stderr, "quadlab: %s, stopping\n", signal == SIGINT ? "SIGINT" : "SIGTERM");
    app.http().stop();
  });
  std::printf("quadlab serving %s\n", serving_url(o.host, port, *token).c_str());
  std::fflush(stdout);
  const bool ok = app.http().listen_after_bind();
  done = true;
  pthread_kill(waiter.native_handle(), SIGTERM);  // wakes the waiter if listening ended on its own
  waiter.join();
  return ok ? 0 : 1;
}

}  // namespace quadlab::server
