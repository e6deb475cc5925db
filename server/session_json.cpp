#include "session_json.hpp"

#include <charconv>
#include <cmath>

#include "result_codec.hpp"

namespace quadlab::server {

namespace {

nlohmann::json row(const auto& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json matrix(const Mat26& K) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < K.rows(); ++i) a.push_back(row(K.row(i)));
  return a;
}

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  out.append(buf, end);
}

template <class V>
void append_vector(std::string& out, const V& v) {
  out += '[';
  for (int i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    append_number(out, v[i]);
  }
  out += ']';
}

}  // namespace

const char* controller_name(ControllerType type) {
  switch (type) {
    case ControllerType::lqr: return "lqr";
    case ControllerType::tvlqr: return "tvlqr";
    case ControllerType::ilqr: return "ilqr";
  }
  return "unknown";
}

std::string plan_event_tail(const FlightPlan& fp) {
  const Plan& p = fp.plan;
  const double dt = fp.spec->model.dt;
  nlohmann::json j;
  j["controller"] = controller_name(fp.spec->controller.type);
  j["start_step"] = p.start_step;
  nlohmann::json t = nlohmann::json::array(), z = nlohmann::json::array(), u = nlohmann::json::array();
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    t.push_back((p.start_step + static_cast<int>(i)) * dt);
    z.push_back(row(p.z[i]));
  }
  for (const Vec2& ui : p.u) u.push_back(row(ui));
  j["t"] = std::move(t);
  j["z"] = std::move(z);
  j["u"] = std::move(u);
  // The gain at the step the plan starts from: constant for LQR (with its closed-loop spectral
  // radius), the first of the time-varying gains otherwise.
  if (p.lqr)
    j["gains"] = {{"K", matrix(p.lqr->K)}, {"spectral_radius", p.lqr->spectral_radius}};
  else if (!p.policy.K.empty())
    j["gains"] = {{"K", matrix(p.policy.K.front())}, {"spectral_radius", nullptr}};
  else
    j["gains"] = {{"K", matrix(fp.hold.K)}, {"spectral_radius", fp.hold.spectral_radius}};
  nlohmann::json solver = solver_to_json(p.solver);
  solver.erase("log");  // the iterations were streamed as `solver` events already
  j["solver"] = std::move(solver);
  const std::string s = j.dump();
  return s.substr(1);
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
    append_number(out, r.t);
    out += ",\"z\":";
    append_vector(out, r.z);
    out += ",\"u\":";
    append_vector(out, r.u);
    out += ",\"z_des\":";
    append_vector(out, r.z_des);
    out += '}';
  }
  out += "],\"dropped\":";
  out += std::to_string(dropped);
  out += '}';
  return out;
}

nlohmann::json status_to_json(const StatusSnapshot& s) {
  return {{"status", s.status}, {"t", s.t}, {"step", s.step}, {"speed", s.speed},
          {"realtime_factor", s.realtime_factor}, {"revision", s.revision}};
}

}  // namespace quadlab::server
