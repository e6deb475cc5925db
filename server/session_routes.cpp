// The live-session routes. Handlers only validate, then hand a spec or a command to the session
// or read its snapshot; the physics runs on the session's own threads. The app has already
// answered 404/405 for paths and methods outside the route table (route_table.cpp).
#include "session_routes.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <optional>

#include "http_util.hpp"
#include "json_fields.hpp"
#include "route_table.hpp"
#include "session.hpp"
#include "solve_gate.hpp"
#include "spec_codec.hpp"
#include "sse.hpp"

namespace quadlab::server {

namespace {

using nlohmann::json;
namespace f = fields;

constexpr double kMinSpeed = 0.1, kMaxSpeed = 10.0;
constexpr double kMaxImpulse = 100.0;  // per component (m/s, rad/s): beyond that it is a typo
constexpr const char* kRetryAfterSeconds = "5";

double read_speed(const json& v) {
  const double speed = f::number(v, "speed");
  if (speed < kMinSpeed || speed > kMaxSpeed) throw invalid_field("speed", "must be between 0.1 and 10");
  return speed;
}

// The spec of a session body sits under "spec": name its fields from the body's root.
Spec merged_or_throw(const std::function<Spec()>& merge) {
  try {
    return merge();
  } catch (const ApiError& e) {
    throw ApiError(e.status, e.code, e.what(), e.field.empty() ? "spec" : "spec." + e.field);
  }
}

SessionCommand read_command(const json& body) {
  f::expect_object(body, "", {"action", "impulse"});
  if (!body.contains("action")) throw invalid_field("action", "is required: pause, resume, reset, step or push");
  SessionCommand c;
  c.action = static_cast<SessionAction>(f::one_of(body["action"], "action", {"pause", "resume", "reset", "step", "push"}));
  if (c.action != SessionAction::push) {
    if (body.contains("impulse")) throw invalid_field("impulse", "only push takes an impulse");
    return c;
  }
  if (!body.contains("impulse")) throw invalid_field("impulse", "push needs an impulse [dvx, dvy, domega]");
  const json& v = body["impulse"];
  if (!v.is_array() || v.size() != 3) throw invalid_field("impulse", "must be an array of 3 numbers [dvx, dvy, domega]");
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string field = f::element("impulse", i);
    c.impulse[static_cast<int>(i)] = f::number(v[i], field);
    if (std::abs(c.impulse[static_cast<int>(i)]) > kMaxImpulse) throw invalid_field(field, "must be within ±100");
  }
  return c;
}

std::optional<std::uint64_t> last_event_id(const httplib::Request& req) {
  const std::string s = req.get_header_value("Last-Event-ID");
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;  // ignore junk
  return id;
}

template <class F>
httplib::Server::Handler route(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) { guarded(res, [&] { f(req, res); }); };
}

}  // namespace

void register_session_routes(httplib::Server& server, SessionManager& sessions, SolveGate& solves, StreamGate& streams) {
  const auto session_at = [&sessions](const httplib::Request& req) {
    std::shared_ptr<Session> s = sessions.find(req.matches[1].str());
    if (!s) throw ApiError(404, "not_found", "no session \"" + req.matches[1].str() + "\"");
    s->touch();
    return s;
  };

  server.Post("/api/sessions", route([&sessions, &solves](const httplib::Request& req, httplib::Response& res) {
    const json body = read_json_body(req);
    f::expect_object(body, "", {"spec", "speed"});
    const json spec_json = body.value("spec", json::object());
    if (!spec_json.is_object()) throw invalid_field("spec", "must be a JSON object");
    const Spec spec = merged_or_throw([&] { return spec_from_json(spec_json); });
    const double speed = body.contains("speed") ? read_speed(body["speed"]) : 1.0;
    validate_live(spec.model, speed, "spec.model");
    std::shared_ptr<Session> s;
    const SolveGate::Slot slot(solves);  // the first plan is solved here, on the request's worker
    if (!slot.ok()) {
      res.set_header("Retry-After", "1");
      throw ApiError(429, "too_many_requests", solves.busy_message());
    }
    try {
      s = sessions.create(spec, speed);
    } catch (const ApiError& e) {
      if (e.status == 503) res.set_header("Retry-After", kRetryAfterSeconds);
      throw;
    }
    json view = s->view();
    view["events_url"] = "/api/sessions/" + s->id() + "/events";
    res.set_header("Location", "/api/sessions/" + s->id());
    send_json(res, view, 201);
  }));

  const std::string one = route_regex("/api/sessions/{id}");
  server.Get(one, route([session_at](const httplib::Request& req, httplib::Response& res) {
    send_json(res, session_at(req)->view());
  }));

  server.Patch(one, route([session_at](const httplib::Request& req, httplib::Response& res) {
    const auto s = session_at(req);
    const json body = read_json_body(req);
    f::expect_object(body, "", {"spec", "speed"});
    // Everything is validated before anything changes.
    const std::optional<double> speed =
        body.contains("speed") ? std::optional<double>(read_speed(body["speed"])) : std::nullopt;
    const json* spec_patch = body.contains("spec") ? &body["spec"] : nullptr;
    if (spec_patch != nullptr && !spec_patch->is_object()) throw invalid_field("spec", "must be a JSON object");
    try {
      s->edit(spec_patch, speed);
    } catch (const ApiError& e) {
      if (e.status != 422) throw;  // only the merge answers 422
      throw ApiError(e.status, e.code, e.what(), e.field.empty() ? "spec" : "spec." + e.field);
    }
    send_json(res, s->view());
  }));

  server.Delete(one, route([&sessions](const httplib::Request& req, httplib::Response& res) {
    if (!sessions.erase(req.matches[1].str()))
      throw ApiError(404, "not_found", "no session \"" + req.matches[1].str() + "\"");
    res.status = 204;
  }));

  server.Post(route_regex("/api/sessions/{id}/commands"),
              route([session_at](const httplib::Request& req, httplib::Response& res) {
                const auto s = session_at(req);
                s->command(read_command(read_json_body(req)));
                send_json(res, s->view());
              }));

  server.Get(route_regex("/api/sessions/{id}/events"),
             route([session_at, &streams](const httplib::Request& req, httplib::Response& res) {
               serve_events(res, session_at(req), last_event_id(req), streams);
             }));
}

}  // namespace quadlab::server
