#include "route_table.hpp"

#include <stdexcept>

#include "http_util.hpp"
#include "route_handlers.hpp"

namespace quadlab::server {

namespace {

constexpr std::string_view kJson = "application/json";
constexpr std::string_view kEvents = "text/event-stream";
constexpr bool kBounded = true;

// Splits off the next "/segment" of s (without the slash).
std::string_view next_segment(std::string_view& s) {
  s.remove_prefix(1);
  const std::size_t end = s.find('/');
  const std::string_view segment = s.substr(0, end);
  s = end == std::string_view::npos ? std::string_view() : s.substr(end);
  return segment;
}

}  // namespace

const std::vector<Route>& api_routes() {
  static const std::vector<Route> routes = {
      {"GET", "/api/health", "Liveness, version and the number of live sessions", "", "Health", 200, kJson, false,
       get_health},
      {"GET", "/api/scenarios", "Every scenario with its default spec", "", "ScenarioList", 200, kJson, false,
       get_scenarios},
      {"GET", "/api/scenarios/{name}", "The default spec of one scenario", "", "Spec", 200, kJson, false,
       get_scenario},
      {"POST", "/api/runs", "Plan and fly a whole run (JSON, or CSV with ?format=csv or Accept: text/csv)",
       "SpecPatch", "Result", 200, kJson, kBounded, post_runs, true},
      {"POST", "/api/compare", "Fly variants of a spec on the same pushes; their results and a table",
       "CompareRequest", "Comparison", 200, kJson, kBounded, post_compare},
      {"POST", "/api/linearize", "A and B of the discrete step at (z, u)", "LinearizeRequest", "Linearization", 200,
       kJson, kBounded, post_linearize},
      {"POST", "/api/lqr", "Infinite-horizon LQR about (z, u): K, P and the closed-loop spectrum", "LqrRequest",
       "LqrSolution", 200, kJson, kBounded, post_lqr},
      {"GET", "/api/openapi.json", "This document", "", "OpenApiDocument", 200, kJson, false, get_openapi},
      {"POST", "/api/sessions", "Start a live session", "SessionCreate", "SessionCreated", 201, kJson, false,
       post_session},
      {"GET", "/api/sessions/{id}", "A live session's view", "", "SessionView", 200, kJson, false, get_session},
      {"PATCH", "/api/sessions/{id}", "Change the spec or speed; re-solves in the background", "SessionPatch",
       "SessionView", 200, kJson, false, patch_session},
      {"DELETE", "/api/sessions/{id}", "Stop and forget a session", "", "", 204, "", false, delete_session},
      {"POST", "/api/sessions/{id}/commands", "pause, resume, reset, step or push", "SessionCommand", "SessionView",
       200, kJson, false, post_session_command},
      {"GET", "/api/sessions/{id}/events", "Server-sent events: frame, plan, solver, status, error", "", "", 200,
       kEvents, false, get_session_events},
      {"GET", "/api/sessions/{id}/recording",
       "Every step since the last reset (JSON, or CSV with ?format=csv or Accept: text/csv)", "", "SessionRecording",
       200, kJson, false, get_session_recording, true},
      {"GET", "/api/sessions/{id}/metrics",
       "The current run's comparison-table row so far (?steps=K: its first K steps), as POST /api/compare scores one",
       "", "SessionMetrics", 200, kJson, false, get_session_metrics},
      {"POST", "/api/sweeps", "Start a Monte-Carlo sweep in the background (the `quadlab sweep` document)",
       "SweepRequest", "SweepCreated", 202, kJson, kBounded, post_sweep},
      {"GET", "/api/sweeps/{id}", "A sweep's state, progress and the aggregates of its finished cells", "",
       "SweepView", 200, kJson, false, get_sweep},
      {"DELETE", "/api/sweeps/{id}", "Cancel a sweep and forget it and its rows", "", "", 204, "", false,
       delete_sweep},
      {"GET", "/api/sweeps/{id}/events", "Server-sent events: progress, cell, end", "", "", 200, kEvents, false,
       get_sweep_events},
      {"GET", "/api/sweeps/{id}/rows", "Every row so far, in run order (JSON, or CSV with ?format=csv or Accept: text/csv)",
       "", "SweepRows", 200, kJson, false, get_sweep_rows, true},
  };
  return routes;
}

bool path_matches(std::string_view pattern, std::string_view path) {
  while (!pattern.empty() && !path.empty()) {
    if (pattern[0] != '/' || path[0] != '/') return false;
    const std::string_view want = next_segment(pattern);
    const std::string_view have = next_segment(path);
    const bool parameter = want.size() > 2 && want.front() == '{' && want.back() == '}';
    if (parameter ? have.empty() : want != have) return false;
  }
  return pattern.empty() && path.empty();
}

const Route* find_route(std::string_view method, std::string_view path) {
  for (const Route& r : api_routes())
    if (r.method == method && path_matches(r.path, path)) return &r;
  return nullptr;
}

std::string allowed_methods(std::string_view path) {
  std::string allow;
  for (const Route& r : api_routes())
    if (path_matches(r.path, path)) allow += (allow.empty() ? "" : ", ") + std::string(r.method);
  return allow;
}

std::string route_regex(std::string_view pattern) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '{') {
      i = pattern.find('}', i);
      out += "([^/]+)";
    } else {
      if (std::string_view(".+*?()[]{}^$|\\").find(pattern[i]) != std::string_view::npos) out += '\\';
      out += pattern[i];
    }
  }
  return out;
}

std::string route_path(RouteHandler handler, std::string_view value) {
  for (const Route& r : api_routes()) {
    if (r.handler != handler) continue;
    const std::size_t open = r.path.find('{'), close = r.path.find('}');
    if (open == std::string_view::npos) return std::string(r.path);
    return std::string(r.path.substr(0, open)) + std::string(value) + std::string(r.path.substr(close + 1));
  }
  throw std::logic_error("route table: no route for this handler");
}

void register_api_routes(httplib::Server& server, RouteContext& context) {
  for (const Route& r : api_routes()) {
    const httplib::Server::Handler handler = [&r, &context](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] { r.handler(req, res, context); });
    };
    const std::string pattern = route_regex(r.path);
    if (r.bounded_body && r.method == "POST")
      server.Post(pattern, bounded(handler));
    else if (r.method == "GET")
      server.Get(pattern, handler);
    else if (r.method == "POST")
      server.Post(pattern, handler);
    else if (r.method == "PATCH")
      server.Patch(pattern, handler);
    else if (r.method == "DELETE")
      server.Delete(pattern, handler);
    else
      throw std::logic_error("route table: no registration for method " + std::string(r.method));
  }
}

}  // namespace quadlab::server
