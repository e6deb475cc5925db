// Results as JSON and CSV. Numbers are written in their shortest round-trip form, so a client
// reading the CSV or the JSON gets back exactly the doubles the solver produced. JSON cannot carry
// NaN or ±inf; nlohmann writes them as null, which is what a diverged solve shows.
#include <charconv>

#include "result_codec.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

template <class M>
json matrix(const M& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

template <class V>
json rows_of(const std::vector<V>& vs) {
  json rows = json::array();
  for (const V& v : vs) rows.push_back(std::vector<double>(v.data(), v.data() + v.size()));
  return rows;
}

json metrics_to_json(const Metrics& m) {
  return {{"cost", m.cost},
          {"max_position_error", m.max_position_error},
          {"rms_position_error", m.rms_position_error},
          {"final_state", std::vector<double>(m.final_state.data(), m.final_state.data() + 6)},
          {"u_min_seen", m.u_min_seen},
          {"u_max_seen", m.u_max_seen},
          {"saturated_steps", m.saturated_steps}};
}

void append_number(std::string& out, double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, ec == std::errc() ? end : buf);
}

template <class V>
void append_row(std::string& out, const V& v) {
  for (int i = 0; i < v.size(); ++i) {
    out += ',';
    append_number(out, v[i]);
  }
}

}  // namespace

json solver_to_json(const SolverReport& r) {
  json history = json::array();
  json log = json::array();
  for (const IterationInfo& it : r.log) {
    history.push_back(it.cost);
    log.push_back({{"iteration", it.iteration}, {"cost", it.cost}, {"alpha", it.alpha},
                   {"regularization", it.regularization}, {"ms", it.ms}});
  }
  return {{"status", to_string(r.status)}, {"iterations", r.iterations}, {"cost", r.cost},
          {"solve_ms", r.solve_ms},        {"cost_history", history},    {"log", log}};
}

json lqr_to_json(const LqrSolution& lqr) {
  json eigenvalues = json::array();
  for (const auto& e : lqr.eigenvalues) eigenvalues.push_back({e.real(), e.imag()});
  const char* status = lqr.converged ? "converged" : (lqr.P.allFinite() ? "max_iterations" : "diverged");
  return {{"K", matrix(lqr.K)},
          {"P", matrix(lqr.P)},
          {"eigenvalues", eigenvalues},
          {"spectral_radius", lqr.spectral_radius},
          {"status", status},
          {"iterations", lqr.iterations},
          {"residual", lqr.residual}};
}

json jacobians_to_json(const Jacobians& J) { return {{"A", matrix(J.A)}, {"B", matrix(J.B)}}; }

json result_to_json(const Spec& spec, const RunResult& result) {
  const Trajectory& tr = result.trajectory;
  json j = {{"spec", spec_to_json(spec)},
            {"t", tr.t},
            {"z", rows_of(tr.z)},
            {"u", rows_of(tr.u)},
            {"z_des", rows_of(tr.z_des)},
            {"metrics", metrics_to_json(result.metrics)},
            {"solver", solver_to_json(result.plan.solver)}};
  if (result.plan.lqr)
    j["gains"] = {{"K", matrix(result.plan.lqr->K)},
                  {"P", matrix(result.plan.lqr->P)},
                  {"spectral_radius", result.plan.lqr->spectral_radius}};
  return j;
}

std::string result_to_csv(const RunResult& result) {
  const Trajectory& tr = result.trajectory;
  std::string out = "t,x,vx,y,vy,theta,omega,u1,u2,x_des,vx_des,y_des,vy_des,theta_des,omega_des\n";
  out.reserve(out.size() + tr.z.size() * 15 * 22);
  for (std::size_t n = 0; n < tr.z.size(); ++n) {
    append_number(out, tr.t[n]);
    append_row(out, tr.z[n]);
    if (n < tr.u.size())
      append_row(out, tr.u[n]);
    else
      out += ",,";  // the state after the last step has no control
    append_row(out, tr.z_des[n]);
    out += '\n';
  }
  return out;
}

}  // namespace quadlab::server
