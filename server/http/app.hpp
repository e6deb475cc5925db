#pragma once
// The HTTP application: one httplib::Server with the REST routes, the session routes, the static
// web app, the access checks (Host, Origin, token), the one error shape for 4xx, the body limit and the request log.
// main.cpp and the API tests build it the same way.
#include <memory>
#include <string>

#include "access_guard.hpp"
#include "api_limits.hpp"
#include "guarded_server.hpp"
#include "route_context.hpp"
#include "session_manager.hpp"
#include "sweep_manager.hpp"

namespace quadlab::server {

class SolveGate;
class StreamGate;

struct AppConfig {
  std::string web_root = "web/dist";
  AccessConfig access;  // Host names, token (access_guard.hpp)  // the built web app; a missing folder gives a hint, not a crash
  SessionConfig sessions;
  int threads = 64;          // workers; each open SSE stream holds one (raised to fit max_sessions)
  int rest_workers = 16;     // workers no event stream may take: REST is answered while streams are open
  int streams_per_session = 8;
  ConnectionLimits connections;  // caps and deadlines of the connection layer (guarded_server.hpp)
  bool log_requests = true;  // one line per request on stderr: method, path, status, ms
  int max_solves = 0;        // concurrent POST /api/runs solves before 429; 0 = hardware threads
  // Sweeps (docs/API.md, "Sweeps"). Their rows go to a folder of this server's own, made under
  // sweep_dir (empty: the system's temp folder) and removed at shutdown.
  std::string sweep_dir;
  int max_sweeps = kMaxSweeps;  // kept in all (finished ones evicted oldest first); beyond, 429
  int max_running_sweeps = kMaxRunningSweeps;  // running at once; the others are "queued"
  int sweep_jobs = 0;          // worker threads of a running sweep; 0 = hardware threads
};

class App {
 public:
  explicit App(AppConfig config);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // Binds `host`:`port` (0: any free port) and takes them as the server's own names; the port, or
  // -1 when it cannot be bound. Then http().listen_after_bind() serves.
  int bind(const std::string& host, int port);

  GuardedServer& http() { return http_; }
  SessionManager& sessions() { return sessions_; }
  StreamGate& streams() { return *streams_; }
  SolveGate& solves() { return *solves_; }
  SweepManager& sweeps() { return *sweeps_; }
  const AppConfig& config() const { return config_; }

 private:
  void install_handlers();

  AppConfig config_;
  AccessGuard access_;
  std::unique_ptr<SolveGate> solves_;   // before sessions_: their re-planners wait on it until they stop
  SessionManager sessions_;             // declared before http_: handlers use it until http_ is gone
  std::unique_ptr<StreamGate> streams_;
  std::unique_ptr<SweepManager> sweeps_;  // after solves_: its workers hold the gate's slots
  GuardedServer http_;
  RouteContext routes_;
};

}  // namespace quadlab::server
