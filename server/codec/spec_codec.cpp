// Spec ↔ JSON. Reading is a merge: each key present in the partial JSON overwrites that field of
// a copy of the base (objects recurse key by key, arrays and scalars replace), so a client can send
// {"controller": {"R": [2, 2]}} and keep every other default. Types are checked while reading;
// ranges are checked once, on the merged result, by validate() (spec_validate.cpp).
#include <cmath>

#include "json_fields.hpp"
#include "quadlab/scenarios.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

namespace {

json vec(const auto& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Thrust limits: null when neither rotor is limited, else [u1, u2] with null for an open side.
json limit_to_json(const Vec2& u) {
  if (!std::isfinite(u[0]) && !std::isfinite(u[1])) return nullptr;
  json a = json::array();
  for (int i = 0; i < 2; ++i) a.push_back(std::isfinite(u[i]) ? json(u[i]) : json(nullptr));
  return a;
}

// null (no limit), a number (both rotors) or a pair whose entries may be null.
Vec2 limit_from_json(const json& v, const std::string& path, double open) {
  if (v.is_null()) return Vec2::Constant(open);
  if (v.is_number()) return Vec2::Constant(f::number(v, path));
  if (!v.is_array() || v.size() != 2) throw invalid_field(path, "must be null, a number or an array of 2");
  Vec2 u;
  for (int i = 0; i < 2; ++i) u[i] = v[i].is_null() ? open : f::number(v[i], f::element(path, i));
  return u;
}

json segment_to_json(const Segment& s) {
  return {{"from", s.from}, {"to", s.to}, {"Q", vec(s.Q)}, {"target", vec(s.target)}};
}

void merge_model(ModelParams& m, const json& v, const std::string& path) {
  f::expect_object(v, path, {"mass", "inertia", "arm", "gravity", "dt", "integrator"});
  for (const auto& [key, x] : v.items()) {
    const std::string at = f::member(path, key);
    if (key == "mass") m.mass = f::number(x, at);
    else if (key == "inertia") m.inertia = f::number(x, at);
    else if (key == "arm") m.arm = f::number(x, at);
    else if (key == "gravity") m.gravity = f::number(x, at);
    else if (key == "dt") m.dt = f::number(x, at);
    else m.integrator = f::enum_value<Integrator>(x, at);
  }
}

void merge_reference(ReferenceSpec& r, const json& v, const std::string& path) {
  f::expect_object(v, path, {"type", "target", "radius", "period_steps", "theta"});
  for (const auto& [key, x] : v.items()) {
    const std::string at = f::member(path, key);
    if (key == "type") r.type = f::enum_value<ReferenceType>(x, at);
    else if (key == "target") r.target = f::vec6(x, at);
    else if (key == "radius") r.radius = f::number(x, at);
    else if (key == "period_steps") r.period_steps = f::integer(x, at);
    else r.theta = f::number(x, at);
  }
}

void merge_mpc(MpcSettings& m, const json& v, const std::string& path) {
  f::expect_object(v, path, {"horizon", "replan_every", "max_iterations", "delay_steps"});
  for (const auto& [key, x] : v.items()) {
    const std::string at = f::member(path, key);
    if (key == "horizon") m.horizon = f::integer(x, at);
    else if (key == "replan_every") m.replan_every = f::integer(x, at);
    else if (key == "max_iterations") m.max_iterations = f::integer(x, at);
    else m.delay_steps = f::integer(x, at);
  }
}

void merge_controller(ControllerSpec& c, const json& v, const std::string& path) {
  f::expect_object(v, path,
                   {"type", "Q", "R", "schedule", "u_min", "u_max", "max_iterations", "tolerance", "initial_controls",
                    "mpc"});
  for (const auto& [key, x] : v.items()) {
    const std::string at = f::member(path, key);
    if (key == "type") c.type = f::enum_value<ControllerType>(x, at);
    else if (key == "Q") c.Q = f::vec6(x, at);
    else if (key == "R") c.R = f::vec2(x, at);
    else if (key == "u_min") c.u_min = limit_from_json(x, at, -INFINITY);
    else if (key == "u_max") c.u_max = limit_from_json(x, at, INFINITY);
    else if (key == "max_iterations") c.max_iterations = f::integer(x, at);
    else if (key == "tolerance") c.tolerance = f::number(x, at);
    else if (key == "initial_controls") c.initial_controls = f::enum_value<InitialControls>(x, at);
    else if (key == "mpc") merge_mpc(c.mpc, x, at);
    else {
      if (!x.is_array()) throw invalid_field(at, "must be an array of segments");
      c.schedule.clear();
      for (std::size_t i = 0; i < x.size(); ++i) c.schedule.push_back(segment_from_json(x[i], f::element(at, i)));
    }
  }
}

void merge_disturbance(DisturbanceSpec& d, const json& v, const std::string& path) {
  f::expect_object(v, path, {"enabled", "period_steps", "magnitude", "seed"});
  for (const auto& [key, x] : v.items()) {
    const std::string at = f::member(path, key);
    if (key == "enabled") d.enabled = f::boolean(x, at);
    else if (key == "period_steps") d.period_steps = f::integer(x, at);
    else if (key == "magnitude") d.magnitude = f::number(x, at);
    else d.seed = f::unsigned_integer(x, at);
  }
}

// The spec to start from: base, unless the partial names another scenario.
Spec starting_point(const Spec& base, const json& partial) {
  if (!partial.contains("scenario")) return base;
  const std::string name = f::string(partial["scenario"], "scenario");
  if (name == base.scenario) return base;
  if (auto spec = scenario_spec(name)) return *spec;
  std::string known;
  for (const Scenario& s : scenarios()) known += (known.empty() ? "" : ", ") + s.name;
  throw invalid_field("scenario", "unknown scenario \"" + name + "\"; one of " + known);
}

}  // namespace

Segment segment_from_json(const json& v, const std::string& path) {
  f::expect_object(v, path, {"from", "to", "Q", "target"});
  for (const char* key : {"from", "to", "Q"})
    if (!v.contains(key)) throw invalid_field(f::member(path, key), "is required");
  Segment s;
  s.from = f::integer(v["from"], f::member(path, "from"));
  s.to = f::integer(v["to"], f::member(path, "to"));
  s.Q = f::vec6(v["Q"], f::member(path, "Q"));
  if (v.contains("target")) s.target = f::vec6(v["target"], f::member(path, "target"));
  return s;
}

json model_to_json(const ModelParams& m) {
  return {{"mass", m.mass},       {"inertia", m.inertia}, {"arm", m.arm},
          {"gravity", m.gravity}, {"dt", m.dt},           {"integrator", name_of(m.integrator)}};
}

json spec_to_json(const Spec& s) {
  const ReferenceSpec& r = s.reference;
  const ControllerSpec& c = s.controller;
  json schedule = json::array();
  for (const Segment& seg : c.schedule) schedule.push_back(segment_to_json(seg));
  return {
      {"scenario", s.scenario},
      {"model", model_to_json(s.model)},
      {"horizon", s.horizon},
      {"initial_state", vec(s.initial_state)},
      {"reference",
       {{"type", name_of(r.type)}, {"target", vec(r.target)}, {"radius", r.radius},
        {"period_steps", r.period_steps}, {"theta", r.theta}}},
      {"controller",
       {{"type", name_of(c.type)}, {"Q", vec(c.Q)}, {"R", vec(c.R)},
        {"schedule", schedule}, {"u_min", limit_to_json(c.u_min)}, {"u_max", limit_to_json(c.u_max)},
        {"max_iterations", c.max_iterations}, {"tolerance", c.tolerance},
        {"initial_controls", name_of(c.initial_controls)},
        {"mpc",
         {{"horizon", c.mpc.horizon}, {"replan_every", c.mpc.replan_every},
          {"max_iterations", c.mpc.max_iterations}, {"delay_steps", c.mpc.delay_steps}}}}},
      {"disturbance",
       {{"enabled", s.disturbance.enabled}, {"period_steps", s.disturbance.period_steps},
        {"magnitude", s.disturbance.magnitude}, {"seed", s.disturbance.seed}}},
      {"on_end", name_of(s.on_end)},
  };
}

json scenarios_to_json() {
  json list = json::array();
  for (const Scenario& s : scenarios())
    list.push_back({{"name", s.name}, {"description", s.description}, {"spec", spec_to_json(s.spec)}});
  return {{"scenarios", list}};
}

Spec merge_spec(const Spec& base, const json& partial) {
  f::expect_object(partial, "",
                   {"scenario", "model", "horizon", "initial_state", "reference", "controller", "disturbance", "on_end"});
  Spec s = starting_point(base, partial);
  for (const auto& [key, x] : partial.items()) {
    if (key == "model") merge_model(s.model, x, key);
    else if (key == "horizon") s.horizon = f::integer(x, key);
    else if (key == "initial_state") s.initial_state = f::vec6(x, key);
    else if (key == "reference") merge_reference(s.reference, x, key);
    else if (key == "controller") merge_controller(s.controller, x, key);
    else if (key == "disturbance") merge_disturbance(s.disturbance, x, key);
    else if (key == "on_end") s.on_end = f::enum_value<OnEnd>(x, key);
  }
  validate(s);
  return s;
}

Spec spec_from_json(const json& partial) {
  return merge_spec(*scenario_spec("hover"), partial);
}

ModelParams model_from_json(const json& partial, const std::string& path) {
  ModelParams m;
  merge_model(m, partial, path);
  validate_model(m, path);
  return m;
}

}  // namespace quadlab::server
