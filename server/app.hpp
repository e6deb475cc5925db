#pragma once
// The HTTP application: one httplib::Server with the REST routes, the session routes, the static
// web app, the one error shape for 400/404/405/411/413/415, the body limit and the request log.
// main.cpp and the API tests build it the same way.
#include <memory>
#include <string>

// Eigen (through session_manager.hpp) before httplib.h: httplib pulls in <resolv.h>, whose
// `_res` macro breaks Eigen headers included after it.
#include "session_manager.hpp"

#include <httplib.h>

namespace quadlab::server {

class SolveGate;

struct AppConfig {
  std::string web_root = "web/dist";  // the built web app; a missing folder gives a hint, not a crash
  SessionConfig sessions;
  int threads = 64;          // workers; each open SSE stream holds one (raised to fit max_sessions)
  bool log_requests = true;  // one line per request on stderr: method, path, status, ms
  int max_solves = 0;        // concurrent POST /api/runs solves before 429; 0 = hardware threads
};

class App {
 public:
  explicit App(AppConfig config);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  httplib::Server& http() { return http_; }
  SessionManager& sessions() { return sessions_; }
  const AppConfig& config() const { return config_; }

 private:
  void install_handlers();

  AppConfig config_;
  SessionManager sessions_;             // declared before http_: handlers use it until http_ is gone
  std::unique_ptr<SolveGate> solves_;
  httplib::Server http_;
};

}  // namespace quadlab::server
