// Results as JSON and CSV (numbers as number_format.hpp writes them; a diverged solve shows null).
#include "result_codec.hpp"

#include "number_format.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

json metrics_to_json(const Metrics& m) {
  return {{"cost", m.cost},
          {"max_position_error", m.max_position_error},
          {"rms_position_error", m.rms_position_error},
          {"final_state", json_row(m.final_state)},
          {"u_min_seen", m.u_min_seen},
          {"u_max_seen", m.u_max_seen},
          {"saturated_steps", m.saturated_steps}};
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
  return {{"status", name_of(r.status)}, {"iterations", r.iterations}, {"cost", r.cost},
          {"solve_ms", r.solve_ms},        {"cost_history", history},    {"log", log}};
}

json lqr_to_json(const LqrSolution& lqr) {
  json eigenvalues = json::array();
  for (const auto& e : lqr.eigenvalues) eigenvalues.push_back({e.real(), e.imag()});
  return {{"K", json_matrix(lqr.K)},
          {"P", json_matrix(lqr.P)},
          {"eigenvalues", eigenvalues},
          {"spectral_radius", lqr.spectral_radius},
          {"status", name_of(lqr_status(lqr))},
          {"iterations", lqr.iterations},
          {"residual", lqr.residual}};
}

json jacobians_to_json(const Jacobians& J) { return {{"A", json_matrix(J.A)}, {"B", json_matrix(J.B)}}; }

json result_to_json(const Spec& spec, const RunResult& result) {
  const Trajectory& tr = result.trajectory;
  json j = {{"spec", spec_to_json(spec)},
            {"t", tr.t},
            {"z", json_rows(tr.z)},
            {"u", json_rows(tr.u)},
            {"z_des", json_rows(tr.z_des)},
            {"metrics", metrics_to_json(result.metrics)},
            {"solver", solver_to_json(result.plan.solver)}};
  if (result.plan.lqr)
    j["gains"] = {{"K", json_matrix(result.plan.lqr->K)},
                  {"P", json_matrix(result.plan.lqr->P)},
                  {"spectral_radius", result.plan.lqr->spectral_radius}};
  if (result.mpc) {
    const MpcStats& m = *result.mpc;
    j["mpc"] = {{"replans", m.replans},
                {"iterations", m.iterations},
                {"solve_ms", {{"p50", m.solve_ms_p50}, {"p99", m.solve_ms_p99}, {"max", m.solve_ms_max}}}};
  }
  return j;
}

std::string result_to_csv(const RunResult& result) {
  const Trajectory& tr = result.trajectory;
  std::string out(kTrajectoryCsvHeader);
  out.reserve(out.size() + tr.z.size() * 15 * 22);
  for (std::size_t n = 0; n < tr.z.size(); ++n) {
    append_number(out, tr.t[n]);
    append_csv_cells(out, tr.z[n]);
    if (n < tr.u.size())
      append_csv_cells(out, tr.u[n]);
    else
      out += ",,";  // the state after the last step has no control
    append_csv_cells(out, tr.z_des[n]);
    out += '\n';
  }
  return out;
}

}  // namespace quadlab::server
