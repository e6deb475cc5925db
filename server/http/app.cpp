#include "app.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <optional>
#include <cstdio>
#include <thread>

#include <sys/socket.h>

#include "http_util.hpp"
#include "route_table.hpp"
#include "solve_gate.hpp"
#include "sse.hpp"
#include "static_files.hpp"
#include "sweep_codec.hpp"

namespace quadlab::server {

namespace {

using Clock = std::chrono::steady_clock;
using httplib::Server;

std::string lower_trimmed(std::string s) {
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  s.erase(s.begin(), std::find_if_not(s.begin(), s.end(), space));
  s.erase(std::find_if_not(s.rbegin(), s.rend(), space).base(), s.end());
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Header values compare case-insensitively (RFC 9110 §5.5): httplib takes "Chunked" as chunked.
bool is_chunked(const httplib::Request& req) {
  return lower_trimmed(req.get_header_value("Transfer-Encoding")) == "chunked";
}

bool has_body(const httplib::Request& req) {
  return req.has_header("Transfer-Encoding") || req.get_header_value_count("Content-Length") > 1 ||
         (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
}

// A body whose length two readers could read two ways is refused (RFC 9112 §6.3): httplib would
// take "abc" as 0, use the first of two lengths, and ignore a coding it does not know.
std::optional<ApiError> ambiguous_framing(const httplib::Request& req) {
  const auto bad = [](std::string message) { return ApiError(ErrorCode::bad_request, std::move(message)); };
  if (req.has_header("Transfer-Encoding")) {
    if (req.get_header_value_count("Transfer-Encoding") > 1 || !is_chunked(req))
      return bad("Transfer-Encoding: only chunked is supported");
    if (req.has_header("Content-Length")) return bad("Content-Length and Transfer-Encoding together");
  }
  if (req.get_header_value_count("Content-Length") > 1) return bad("more than one Content-Length");
  if (req.has_header("Content-Length")) {
    const std::string length = req.get_header_value("Content-Length");
    if (length.empty() || length.size() > 19 || length.find_first_not_of("0123456789") != std::string::npos)
      return bad("Content-Length must be a decimal number");
  }
  return std::nullopt;
}

// Answers before httplib reads the body. The body then still sits unread on the connection, so
// the answer says Connection: close, and GuardedServer closes it (it is never read as a request).
Server::HandlerResponse refuse(const httplib::Request& req, httplib::Response& res, const ApiError& error) {
  if (has_body(req)) res.set_header("Connection", "close");
  send_error(res, error);
  return Server::HandlerResponse::Handled;
}

// 404 and 405 (with Allow) from the route table; 411 for a chunked body on a route that would
// buffer it whole (one not registered through bounded()).
Server::HandlerResponse route_api(const httplib::Request& req, httplib::Response& res) {
  if (const auto error = ambiguous_framing(req)) return refuse(req, res, *error);
  const std::string allow = allowed_methods(req.path);
  if (allow.empty()) return refuse(req, res, ApiError(ErrorCode::not_found, "no route " + req.path));
  const Route* route = find_route(req.method == "HEAD" ? "GET" : req.method, req.path);
  if (route == nullptr) {
    res.set_header("Allow", allow);
    return refuse(req, res, ApiError(ErrorCode::method_not_allowed, req.method + " is not allowed here; use " + allow));
  }
  if (is_chunked(req) && !route->bounded_body)
    return refuse(req, res, ApiError(ErrorCode::length_required, "send this body with a Content-Length"));
  // Also for an empty body: a form or a no-cors fetch from another site sends one without a preflight.
  if (!route->request.empty() && req.has_header("Content-Type") && !is_json_media(req.get_header_value("Content-Type")))
    return refuse(req, res, not_json(req.get_header_value("Content-Type")));
  return Server::HandlerResponse::Unhandled;
}

// A request with neither Content-Length nor chunked encoding has no body (RFC 9112 §6.3), but
// httplib 0.11.4 reads such a body until the connection closes, so `curl -X POST` would wait out
// the read timeout. Saying Content-Length: 0 makes it read nothing. The Request is httplib's own
// non-const object, handed to this hook as const.
void no_length_means_no_body(const httplib::Request& req) {
  if (!req.has_header("Content-Length") && !req.has_header("Transfer-Encoding"))
    const_cast<httplib::Request&>(req).set_header("Content-Length", "0");
}

// Outside /api only files are served, and only to GET and HEAD.
Server::HandlerResponse route_static(const httplib::Request& req, httplib::Response& res, const std::string& root) {
  if (const auto error = ambiguous_framing(req)) return refuse(req, res, *error);
  if (req.method == "GET" || req.method == "HEAD") return Server::HandlerResponse::Unhandled;
  if (!resolve_static(root, req.path)) return refuse(req, res, ApiError(ErrorCode::not_found, "no file " + req.path));
  res.set_header("Allow", "GET, HEAD");
  return refuse(req, res, ApiError(ErrorCode::method_not_allowed, req.method + " is not allowed here; use GET, HEAD"));
}

// The error shape for what httplib answers itself (unmatched route, unreadable request, a
// Content-Length over the limit): the code is the status's own (kErrorStatuses). Responses a
// handler already wrote are left as they are.
ApiError error_for_status(int status, const httplib::Request& req) {
  const ErrorCode code = code_of_bare_status(status);
  switch (code) {
    case ErrorCode::bad_request: return ApiError(status, code, "the request could not be read");
    case ErrorCode::not_found: return ApiError(status, code, "no route " + req.path);
    case ErrorCode::payload_too_large: return ApiError(status, code, "the request body is over " + std::to_string(kMaxBodyBytes) + " bytes");
    case ErrorCode::uri_too_long: return ApiError(status, code, "the request URI is too long");
    default: return ApiError(status, code, "HTTP " + std::to_string(status));
  }
}

void log_request(const httplib::Request& req, const httplib::Response& res) {
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - GuardedServer::request_started()).count();
  std::fprintf(stderr, "%s %s %d %.1f ms\n", req.method.c_str(), req.path.c_str(), res.status, ms);
}

// Every open event stream holds a worker for as long as it is open; leave room for REST calls.
int worker_count(const AppConfig& c) {
  return std::max<int>(c.threads, static_cast<int>(c.sessions.max_sessions) + c.rest_workers);
}

// Live sessions' background re-solves share the gate of POST /api/runs.
SessionConfig gated(SessionConfig c, SolveGate& gate) {
  c.session.gate = &gate;
  return c;
}

SweepManagerConfig sweep_config(const AppConfig& c, SolveGate& gate) {
  SweepManagerConfig s;
  s.dir = c.sweep_dir;
  s.max_kept = c.max_sweeps;
  s.max_running = c.max_running_sweeps;
  s.jobs = c.sweep_jobs;
  s.gate = &gate;
  return s;
}

}  // namespace

App::App(AppConfig config)
    : config_(std::move(config)),
      access_(config_.access),
      solves_(std::make_unique<SolveGate>(
          config_.max_solves > 0 ? config_.max_solves : int(std::max(2u, std::thread::hardware_concurrency())))),
      sessions_(gated(config_.sessions, *solves_)),
      streams_(std::make_unique<StreamGate>(worker_count(config_) - config_.rest_workers, config_.streams_per_session)),
      sweeps_(std::make_unique<SweepManager>(sweep_config(config_, *solves_))),
      http_(worker_count(config_), config_.connections),
      routes_{sessions_, *solves_, *streams_, *sweeps_} {
  install_handlers();
  register_api_routes(http_, routes_);
  register_static_routes(http_, config_.web_root);  // last: its pattern takes every non-/api GET
}

App::~App() = default;

int App::bind(const std::string& host, int port) {
  const int bound = port == 0 ? http_.bind_to_any_port(host) : (http_.bind_to_port(host, port) ? port : -1);
  if (bound > 0) access_.listening_on(host, bound);
  return bound;
}

void App::install_handlers() {
  http_.set_payload_max_length(kMaxBodyBytes);
  // httplib's default adds SO_REUSEPORT, which lets a second `quadlab serve` bind the same port
  // and silently take half the connections; SO_REUSEADDR alone still allows a quick restart.
  http_.set_socket_options([](socket_t sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  http_.set_pre_routing_handler([this, root = config_.web_root](const httplib::Request& req, httplib::Response& res) {
    no_length_means_no_body(req);
    if (const auto refused = access_.refusal(req)) {
      if (refused->status == 401) res.set_header("WWW-Authenticate", "Bearer");
      return refuse(req, res, *refused);
    }
    if (access_.log_in(req, res)) return Server::HandlerResponse::Handled;
    const bool api = req.path == "/api" || req.path.rfind("/api/", 0) == 0;
    return api ? route_api(req, res) : route_static(req, res, root);
  });
  http_.set_error_handler(Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return Server::HandlerResponse::Unhandled;
    send_error(res, error_for_status(res.status, req));
    return Server::HandlerResponse::Handled;
  }));
  http_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      send_error(res, ApiError(ErrorCode::internal, e.what()));
    } catch (...) {
      send_error(res, ApiError(ErrorCode::internal, "unknown error"));
    }
  });
  if (config_.log_requests) http_.set_logger(log_request);
}

}  // namespace quadlab::server
