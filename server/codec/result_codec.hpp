#pragma once
// JSON and CSV views of results and plans (docs/API.md, "The result").
#include <string>

#include <nlohmann/json.hpp>

#include "quadlab/lqr.hpp"
#include "quadlab/model.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/run.hpp"

namespace quadlab::server {

nlohmann::json result_to_json(const Spec& spec, const RunResult& result);
std::string result_to_csv(const RunResult& result);

// {"status", "iterations", "cost_history", "solve_ms", "cost", "log": [...]}
nlohmann::json solver_to_json(const SolverReport& report);
// {"K", "P", "eigenvalues": [[re, im]...], "spectral_radius", "status", "iterations"}
nlohmann::json lqr_to_json(const LqrSolution& lqr);
// {"A": 6×6, "B": 6×2}
nlohmann::json jacobians_to_json(const Jacobians& J);

}  // namespace quadlab::server
