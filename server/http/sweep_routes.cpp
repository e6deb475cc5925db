// The sweep handlers (docs/API.md, "Sweeps"). They validate and register; the runs happen on the
// sweep manager's threads (server/sweep), sharing the solve gate with POST /api/runs.
#include "route_handlers.hpp"

#include "http_util.hpp"
#include "route_table.hpp"
#include "sweep_codec.hpp"
#include "sweep_manager.hpp"
#include "sweep_streams.hpp"
#include "sweep_view_codec.hpp"

namespace quadlab::server {

namespace {

using nlohmann::json;

std::shared_ptr<SweepJob> sweep_at(const httplib::Request& req, SweepManager& sweeps) {
  std::shared_ptr<SweepJob> job = sweeps.find(req.matches[1].str());
  if (!job) throw ApiError(ErrorCode::not_found, "no sweep \"" + req.matches[1].str() + "\"");
  return job;
}

}  // namespace

void post_sweep(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  SweepRequest request = parse_sweep(read_json_body(req));
  const long long runs = request.sweep.runs();
  const std::size_t cells = request.sweep.cells.size();
  std::shared_ptr<const SweepLabels> labels = sweep_labels(request);
  const std::shared_ptr<SweepJob> job = c.sweeps.create(std::move(request.sweep), std::move(labels));
  if (!job) {
    res.set_header("Retry-After", kRetryAfterSeconds);
    throw ApiError(ErrorCode::too_many_requests,
                   "all " + std::to_string(c.sweeps.config().max_kept) +
                       " sweeps kept are still queued or running; delete one or retry later");
  }
  const std::string url = route_path(get_sweep, job->id());
  res.set_header("Location", url);
  send_json(res,
            {{"id", job->id()},
             {"state", name_of(job->snapshot(cells).state)},
             {"runs", runs},
             {"cells", cells},
             {"url", url},
             {"events_url", route_path(get_sweep_events, job->id())},
             {"rows_url", route_path(get_sweep_rows, job->id())}},
            202);
}

void get_sweep(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const auto job = sweep_at(req, c.sweeps);
  send_json(res, sweep_view_to_json(*job, job->snapshot()));
}

void delete_sweep(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  if (!c.sweeps.erase(req.matches[1].str()))
    throw ApiError(ErrorCode::not_found, "no sweep \"" + req.matches[1].str() + "\"");
  res.status = 204;
}

void get_sweep_events(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  serve_sweep_events(res, sweep_at(req, c.sweeps), c.streams);
}

void get_sweep_rows(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const bool csv = wants_csv(req);
  serve_sweep_rows(res, sweep_at(req, c.sweeps), csv);
}

}  // namespace quadlab::server
