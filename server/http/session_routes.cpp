// The live-session handlers. They only validate, then hand a spec or a command to the session or
// read its snapshot; the physics runs on the session's own threads. The session answers with
// result codes, mapped to statuses here. The app has already answered 404/405 for paths and
// methods outside the route table.
#include "route_handlers.hpp"

#include <charconv>
#include <limits>
#include <optional>

#include "http_util.hpp"
#include "json_fields.hpp"
#include "recording_codec.hpp"
#include "route_table.hpp"
#include "session.hpp"
#include "session_codec.hpp"
#include "session_manager.hpp"
#include "solve_gate.hpp"
#include "spec_codec.hpp"
#include "sse.hpp"

namespace quadlab::server {

namespace {

using nlohmann::json;
namespace f = fields;

// The spec of a session body sits under "spec": its fields are named from the body's root.
ApiError under_spec(const ApiError& e) {
  return ApiError(e.status, e.code, e.what(), e.field.empty() ? "spec" : "spec." + e.field);
}

template <class F>
auto spec_fields(F&& f) {
  try {
    return f();
  } catch (const ApiError& e) {
    throw under_spec(e);
  }
}

ApiError no_session(const std::string& id) { return ApiError(ErrorCode::not_found, "no session \"" + id + "\""); }

std::shared_ptr<Session> session_at(const httplib::Request& req, SessionManager& sessions) {
  std::shared_ptr<Session> s = sessions.find(req.matches[1].str());
  if (!s) throw no_session(req.matches[1].str());
  s->touch();
  return s;
}

std::optional<std::uint64_t> last_event_id(const httplib::Request& req) {
  const std::string s = req.get_header_value("Last-Event-ID");
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;  // ignore junk
  return id;
}

// ?steps=K: a whole number ≥ 1; absent, every recorded step.
std::size_t steps_param(const httplib::Request& req) {
  if (!req.has_param("steps")) return std::numeric_limits<std::size_t>::max();
  const std::string s = req.get_param_value("steps");
  std::size_t steps = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), steps);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || steps == 0)
    throw invalid_field("steps", "must be a whole number ≥ 1");
  return steps;
}

}  // namespace

void post_session(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const json body = read_json_body(req);
  f::expect_object(body, "", {"spec", "speed"});
  const json spec_json = body.value("spec", json::object());
  if (!spec_json.is_object()) throw invalid_field("spec", "must be a JSON object");
  const Spec spec = spec_fields([&] { return spec_from_json(spec_json); });
  const double speed = body.contains("speed") ? read_speed(body["speed"]) : 1.0;
  validate_live(spec.model, speed, "spec.model");
  const SolveGate::Slot slot(c.solves);  // the first plan is solved here, on the request's worker
  require_slot(slot, c.solves, res);
  const std::shared_ptr<Session> s = c.sessions.create(spec, speed);
  if (!s) {
    res.set_header("Retry-After", kRetryAfterSeconds);
    throw ApiError(ErrorCode::session_limit, "the live-session limit (" +
                                                      std::to_string(c.sessions.config().max_sessions) +
                                                      ") is reached; retry later");
  }
  json view = view_to_json(s->view());
  view["events_url"] = route_path(get_session_events, s->id());
  res.set_header("Location", route_path(get_session, s->id()));
  send_json(res, view, 201);
}

void get_session(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  send_json(res, view_to_json(session_at(req, c.sessions)->view()));
}

void patch_session(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const auto s = session_at(req, c.sessions);
  const json body = read_json_body(req);
  f::expect_object(body, "", {"spec", "speed"});
  // Everything is validated before anything changes.
  const std::optional<double> speed =
      body.contains("speed") ? std::optional<double>(read_speed(body["speed"])) : std::nullopt;
  SpecMerge merge;
  if (body.contains("spec")) {
    const json& patch = body["spec"];
    if (!patch.is_object()) throw invalid_field("spec", "must be a JSON object");
    merge = [&patch](const Spec& newest) { return spec_fields([&] { return merge_spec(newest, patch); }); };
  }
  SessionView after;  // this edit's own view: a later PATCH may already have landed
  switch (s->edit(merge, speed, &after)) {
    case EditStatus::applied: break;
    case EditStatus::closed: throw no_session(s->id());
    case EditStatus::too_fast: throw too_fast_error(speed.value_or(s->view().status.speed), "spec.model");
  }
  send_json(res, view_to_json(after));
}

void delete_session(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  if (!c.sessions.erase(req.matches[1].str())) throw no_session(req.matches[1].str());
  res.status = 204;
}

void post_session_command(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const auto s = session_at(req, c.sessions);
  switch (s->command(read_command(read_json_body(req)))) {
    case CommandStatus::applied: break;
    case CommandStatus::closed: throw no_session(s->id());
    case CommandStatus::queue_full:
      throw ApiError(ErrorCode::too_many_requests, "too many commands queued for this session; retry shortly");
  }
  send_json(res, view_to_json(s->view()));
}

void get_session_events(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  serve_events(res, session_at(req, c.sessions), last_event_id(req), c.streams);
}

void get_session_recording(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const bool csv = wants_csv(req);
  const RunRecording recording = session_at(req, c.sessions)->recording();
  // CSV has no room for them: the run's length and whether it was cut are headers too.
  res.set_header("X-Recording-Total-Steps", std::to_string(recording.total));
  res.set_header("X-Recording-Truncated", recording.truncated() ? "true" : "false");
  if (csv)
    res.set_content(recording_to_csv(recording), "text/csv; charset=utf-8");
  else
    res.set_content(recording_to_json(recording), "application/json");
}

// The live run's row of the comparison table, computed here with the server's definitions so the
// page never re-derives them.
void get_session_metrics(const httplib::Request& req, httplib::Response& res, RouteContext& c) {
  const std::size_t steps = steps_param(req);
  send_json(res, flown_row_to_json(session_at(req, c.sessions)->flown_row(steps)));
}

}  // namespace quadlab::server
