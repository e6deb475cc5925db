// quadlab serve: bind, announce, serve until SIGINT/SIGTERM, then stop cleanly (the listener
// closes, the workers finish their requests, the sessions stop with the App).
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "app.hpp"
#include "cli.hpp"

namespace quadlab::server {

namespace {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

AppConfig app_config(const ServeOptions& o) {
  AppConfig config;
  config.web_root = o.web_root;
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
  std::unique_ptr<App> made;
  try {
    made = std::make_unique<App>(app_config(o));
  } catch (const std::filesystem::filesystem_error& e) {  // the sweep rows folder
    std::fprintf(stderr, "error: --sweep-dir: cannot make the rows folder: %s\n", e.code().message().c_str());
    return kExitBadInput;
  }
  App& app = *made;
  const int port = o.port == 0 ? app.http().bind_to_any_port(o.host) : (app.http().bind_to_port(o.host, o.port) ? o.port : -1);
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
  std::printf("quadlab serving http://%s:%d/\n", o.host.c_str(), port);
  std::fflush(stdout);
  const bool ok = app.http().listen_after_bind();
  done = true;
  pthread_kill(waiter.native_handle(), SIGTERM);  // wakes the waiter if listening ended on its own
  waiter.join();
  return ok ? 0 : 1;
}

}  // namespace quadlab::server
