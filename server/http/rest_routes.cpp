#include "route_handlers.hpp"

#include "compare_codec.hpp"
#include "http_util.hpp"
#include "openapi.hpp"
#include "quadlab/scenarios.hpp"
#include "result_codec.hpp"
#include "session_manager.hpp"
#include "solve_bodies.hpp"
#include "solve_gate.hpp"
#include "spec_codec.hpp"
#include "version.hpp"

namespace quadlab::server {

using nlohmann::json;

void get_health(const httplib::Request&, httplib::Response& res, RouteContext& c) {
  send_json(res, {{"status", "ok"}, {"version", version()}, {"sessions", c.sessions.size()}});
}

void get_scenarios(const httplib::Request&, httplib::Response& res, RouteContext&) {
  send_json(res, scenarios_to_json());
}

void get_scenario(const httplib::Request& req, httplib::Response& res, RouteContext&) {
  const auto spec = scenario_spec(req.matches[1].str());
  if (!spec) throw ApiError(ErrorCode::not_found, "no scenario \"" + req.matches[1].str() + "\"");
  send_json(res, spec_to_json(*spec));
}

void post_runs(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const Spec spec = spec_from_json(read_json_body(req));
  const bool csv = wants_csv(req);
  const SolveGate::Slot slot(c.solves);
  require_slot(slot, c.solves, res);
  const RunResult result = run(spec);
  if (csv)
    res.set_content(result_to_csv(result), "text/csv; charset=utf-8");
  else
    send_json(res, result_to_json(spec, result));
}

void post_compare(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const CompareRequest request = parse_compare(read_json_body(req));
  const SolveGate::Slot slot(c.solves);  // one slot: the variants fly one after another
  require_slot(slot, c.solves, res);
  std::vector<RunResult> runs;
  for (const CompareVariant& v : request.variants) runs.push_back(run(v.spec));
  send_json(res, comparison_to_json(request, runs));
}

void post_linearize(const httplib::Request& req, httplib::Response& res, RouteContext&) {
  send_json(res, linearize(read_json_body(req)));
}

void post_lqr(const httplib::Request& req, httplib::Response& res, RouteContext&) {
  send_json(res, lqr(read_json_body(req)));
}

void get_openapi(const httplib::Request&, httplib::Response& res, RouteContext&) {
  send_json(res, openapi_document());
}

}  // namespace quadlab::server
