#include "route_table.hpp"

namespace quadlab::server {

namespace {

constexpr std::string_view kJson = "application/json";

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
      {"GET", "/api/health", "Liveness, version and the number of live sessions", "", "Health", 200, kJson},
      {"GET", "/api/scenarios", "Every scenario with its default spec", "", "ScenarioList", 200, kJson},
      {"GET", "/api/scenarios/{name}", "The default spec of one scenario", "", "Spec", 200, kJson},
      {"POST", "/api/runs", "Plan and fly a whole run (JSON, or CSV with ?format=csv or Accept: text/csv)",
       "SpecPatch", "Result", 200, kJson, true},
      {"POST", "/api/linearize", "A and B of the discrete step at (z, u)", "LinearizeRequest", "Linearization", 200,
       kJson, true},
      {"POST", "/api/lqr", "Infinite-horizon LQR about (z, u): K, P and the closed-loop spectrum", "LqrRequest",
       "LqrSolution", 200, kJson, true},
      {"GET", "/api/openapi.json", "This document", "", "", 200, kJson},
      {"POST", "/api/sessions", "Start a live session", "SessionCreate", "SessionCreated", 201, kJson},
      {"GET", "/api/sessions/{id}", "A live session's view", "", "SessionView", 200, kJson},
      {"PATCH", "/api/sessions/{id}", "Change the spec or speed; re-solves in the background", "SessionPatch",
       "SessionView", 200, kJson},
      {"DELETE", "/api/sessions/{id}", "Stop and forget a session", "", "", 204, ""},
      {"POST", "/api/sessions/{id}/commands", "pause, resume, reset, step or push", "SessionCommand", "SessionView",
       200, kJson},
      {"GET", "/api/sessions/{id}/events", "Server-sent events: frame, plan, solver, status, error", "", "", 200,
       "text/event-stream"},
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

}  // namespace quadlab::server
