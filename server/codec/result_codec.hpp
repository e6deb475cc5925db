#pragma once
// JSON and CSV views of results and plans (docs/API.md, "The result").
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "quadlab/lqr.hpp"
#include "quadlab/model.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/run.hpp"

namespace quadlab::server {

// The CSV columns of a trajectory (runs and session recordings), with its newline.
inline constexpr std::string_view kTrajectoryCsvHeader =
    "t,x,vx,y,vy,theta,omega,u1,u2,x_des,vx_des,y_des,vy_des,theta_des,omega_des\n";

nlohmann::json result_to_json(const Spec& spec, const RunResult& result);
std::string result_to_csv(const RunResult& result);

// {"status", "iterations", "cost_history", "solve_ms", "cost", "log": [...]}
nlohmann::json solver_to_json(const SolverReport& report);
// {"K", "P", "eigenvalues": [[re, im]...], "spectral_radius", "status", "iterations"}
nlohmann::json lqr_to_json(const LqrSolution& lqr);
// {"A": 6×6, "B": 6×2}
nlohmann::json jacobians_to_json(const Jacobians& J);

}  // namespace quadlab::server
