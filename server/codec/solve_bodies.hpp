#pragma once
// The small solver endpoints, JSON in and JSON out (POST /api/linearize, POST /api/lqr).
#include <nlohmann/json.hpp>

namespace quadlab::server {

// {model?, z?, u?} → {"A", "B"}: the discrete step's Jacobians at (z, u); z defaults to the
// origin, u to hover, model to the study's.
nlohmann::json linearize(const nlohmann::json& body);

// {model?, Q?, R?, z?, u?} → lqr_to_json(): LQR about (z, u) with the diagonal weights Q and R
// (defaults: the hover scenario's).
nlohmann::json lqr(const nlohmann::json& body);

}  // namespace quadlab::server
