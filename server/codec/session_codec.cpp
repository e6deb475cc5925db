#include "session_codec.hpp"

#include <cmath>

#include "compare_codec.hpp"
#include "json_fields.hpp"
#include "live_limits.hpp"
#include "number_format.hpp"
#include "result_codec.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

json view_to_json(const SessionView& v) {
  const SolveCounters& s = v.solves;
  json view = {
      {"id", v.id},
      {"spec", spec_to_json(*v.spec)},
      {"status", name_of(v.status.state)},
      {"speed", v.status.speed},
      {"t", v.status.t},
      {"step", v.status.step},
      {"revision", v.status.revision},
      {"plan_revision", v.plan_revision},
      {"realtime_factor", v.status.realtime_factor},
      {"tracking", name_of(v.status.tracking)},
      {"tracking_error", v.status.tracking_error},
      {"streams", v.streams},
      {"solves", {{"started", s.started}, {"completed", s.completed}, {"superseded", s.superseded}, {"failed", s.failed}}},
      {"last_solve", nullptr},
  };
  if (const auto& last = v.last_solve)
    view["last_solve"] = {{"status", name_of(last->status)}, {"iterations", last->iterations},
                          {"solve_ms", last->solve_ms}, {"cost", last->cost}};
  return view;
}

std::string plan_event_data(const FlightPlan& fp, std::uint64_t revision) {
  const Plan& p = fp.plan;
  const double dt = fp.spec->model.dt;
  json j;
  j["revision"] = revision;
  j["controller"] = name_of(fp.spec->controller.type);
  j["start_step"] = p.start_step;
  json t = json::array();
  for (std::size_t i = 0; i < p.z.size(); ++i) t.push_back((p.start_step + static_cast<int>(i)) * dt);
  j["t"] = std::move(t);
  j["z"] = json_rows(p.z);
  j["u"] = json_rows(p.u);
  // The gain at the step the plan starts from: constant for LQR (with its closed-loop spectral
  // radius), the first of the time-varying gains otherwise.
  if (p.lqr)
    j["gains"] = {{"K", json_matrix(p.lqr->K)}, {"spectral_radius", p.lqr->spectral_radius}};
  else if (!p.policy.K.empty())
    j["gains"] = {{"K", json_matrix(p.policy.K.front())}, {"spectral_radius", nullptr}};
  else
    j["gains"] = {{"K", json_matrix(fp.hold.lqr.K)}, {"spectral_radius", fp.hold.lqr.spectral_radius}};
  json solver = solver_to_json(p.solver);
  solver.erase("log");  // the iterations were streamed as `solver` events already
  j["solver"] = std::move(solver);
  return j.dump();
}

std::string frame_event_data(const std::vector<StepRecord>& steps, std::uint64_t dropped) {
  std::string out;
  out.reserve(64 + steps.size() * 200);
  out += "{\"steps\":[";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const StepRecord& r = steps[i];
    if (i > 0) out += ',';
    out += "{\"n\":";
    out += std::to_string(r.n);
    out += ",\"t\":";
    append_json_number(out, r.t);
    out += ",\"z\":";
    append_json_vector(out, r.z);
    out += ",\"u\":";
    append_json_vector(out, r.u);
    out += ",\"z_des\":";
    append_json_vector(out, r.z_des);
    out += '}';
  }
  out += "],\"dropped\":";
  out += std::to_string(dropped);
  out += '}';
  return out;
}

json status_to_json(const StatusSnapshot& s) {
  return {{"status", name_of(s.state)}, {"t", s.t}, {"step", s.step}, {"speed", s.speed},
          {"realtime_factor", s.realtime_factor}, {"revision", s.revision}, {"tracking", name_of(s.tracking)},
          {"tracking_error", s.tracking_error}};
}

const char* note_event_name(const Note& n) { return n.kind == NoteKind::solver ? "solver" : "error"; }

std::string note_event_data(const Note& n) {
  if (n.kind == NoteKind::error) return json{{"message", n.message}, {"revision", n.revision}}.dump();
  const IterationInfo& i = n.iteration;
  return json{{"revision", n.revision}, {"iteration", i.iteration}, {"cost", i.cost}, {"alpha", i.alpha},
              {"regularization", i.regularization}, {"ms", i.ms}}
      .dump();
}

double read_speed(const json& v) {
  const double speed = f::number(v, "speed");
  if (speed < kMinSpeed || speed > kMaxSpeed)
    throw invalid_field("speed", "must be between " + number_text(kMinSpeed) + " and " + number_text(kMaxSpeed));
  return speed;
}

SessionCommand read_command(const json& body) {
  f::expect_object(body, "", {"action", "impulse"});
  if (!body.contains("action")) throw invalid_field("action", "is required: pause, resume, reset, step or push");
  SessionCommand c;
  c.action = f::enum_value<SessionAction>(body["action"], "action");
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
    if (std::abs(c.impulse[static_cast<int>(i)]) > kMaxImpulse)
      throw invalid_field(field, "must be within ±" + number_text(kMaxImpulse));
  }
  return c;
}

json flown_row_to_json(const std::optional<FlownRow>& row) {
  if (!row) return {{"steps", 0}, {"t", 0.0}, {"metrics", nullptr}};
  return {{"steps", row->steps}, {"t", row->t}, {"metrics", comparison_row_to_json(row->row)}};
}

}  // namespace quadlab::server
