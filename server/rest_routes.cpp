#include "rest_routes.hpp"

#include "http_util.hpp"
#include "openapi.hpp"
#include "quadlab/scenarios.hpp"
#include "result_codec.hpp"
#include "route_table.hpp"
#include "solve_bodies.hpp"
#include "spec_codec.hpp"
#include "version.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// CSV when asked by ?format=csv or by an Accept header that names text/csv.
bool wants_csv(const httplib::Request& req) {
  if (req.has_param("format")) {
    const std::string format = req.get_param_value("format");
    if (format == "csv") return true;
    if (format != "json") throw invalid_field("format", "must be json or csv");
    return false;
  }
  return req.get_header_value("Accept").find("text/csv") != std::string::npos;
}

void post_runs(const httplib::Request& req, httplib::Response& res, SolveGate& solves) {
  const Spec spec = spec_from_json(read_json_body(req));
  const bool csv = wants_csv(req);
  const SolveGate::Slot slot(solves);
  if (!slot.ok()) {
    res.set_header("Retry-After", "1");
    throw ApiError(429, "too_many_requests", solves.busy_message());
  }
  const RunResult result = run(spec);
  if (csv)
    res.set_content(result_to_csv(result), "text/csv; charset=utf-8");
  else
    send_json(res, result_to_json(spec, result));
}

// Wraps a handler in the error shape.
template <class F>
httplib::Server::Handler route(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) { guarded(res, [&] { f(req, res); }); };
}

}  // namespace

void register_rest_routes(httplib::Server& server, SessionManager& sessions, SolveGate& solves) {
  server.Get("/api/health", route([&sessions](const httplib::Request&, httplib::Response& res) {
    send_json(res, {{"status", "ok"}, {"version", version()}, {"sessions", sessions.size()}});
  }));
  server.Get("/api/scenarios", route([](const httplib::Request&, httplib::Response& res) {
    send_json(res, scenarios_to_json());
  }));
  server.Get(route_regex("/api/scenarios/{name}"), route([](const httplib::Request& req, httplib::Response& res) {
    const auto spec = scenario_spec(req.matches[1].str());
    if (!spec) throw ApiError(404, "not_found", "no scenario \"" + req.matches[1].str() + "\"");
    send_json(res, spec_to_json(*spec));
  }));
  server.Post("/api/runs", bounded(route([&solves](const httplib::Request& req, httplib::Response& res) {
    post_runs(req, res, solves);
  })));
  server.Post("/api/linearize", bounded(route([](const httplib::Request& req, httplib::Response& res) {
    send_json(res, linearize(read_json_body(req)));
  })));
  server.Post("/api/lqr", bounded(route([](const httplib::Request& req, httplib::Response& res) {
    send_json(res, lqr(read_json_body(req)));
  })));
  server.Get(route_regex("/api/openapi.json"), route([](const httplib::Request&, httplib::Response& res) {
    send_json(res, openapi_document());
  }));
}

}  // namespace quadlab::server
