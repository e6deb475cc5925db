#pragma once
// JSON ↔ comparisons (docs/API.md, "Comparisons"): POST /api/compare and `quadlab compare` read
// the document through parse_compare only.
//
//   {"base": {...partial spec}, "variants": [{"name": "LQR", "patch": {"controller": {"type": "lqr"}}}, ...]}
//
// Every variant is its patch merged over the base, and flies the base's pushes: a patch that
// changes the disturbance, the horizon or model.dt is refused, so the pushes are the same steps
// and the same impulses for every variant.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "api_limits.hpp"
#include "quadlab/compare.hpp"

namespace quadlab::server {

struct CompareVariant {
  std::string name;
  Spec spec;
};

struct CompareRequest {
  Spec base;
  std::vector<CompareVariant> variants;
};

// Throws ApiError 422 naming the field: "base.model.mass", "variants", "variants[2].name",
// "variants[1].patch.controller.R[0]", "variants[0].patch.disturbance"...
CompareRequest parse_compare(const nlohmann::json& document);

// {"pushes": [{"n", "impulse": [Δvx, Δvy, Δω]}], "runs": [{"name", ...result, "pushes"}],
//  "table": [{"name", "cost", "max_position_error", "rms_position_error", "max_abs_u",
//             "saturated_steps", "settle_time"}]}
nlohmann::json comparison_to_json(const CompareRequest& request, const std::vector<RunResult>& runs);

// One table row without its name: {"cost", "max_position_error", "rms_position_error",
// "max_abs_u", "saturated_steps", "settle_time"} (null when it never settled).
nlohmann::json comparison_row_to_json(const ComparisonRow& row);

// The table as aligned text, one line per variant: `quadlab compare`'s default output.
std::string comparison_table_text(const CompareRequest& request, const std::vector<RunResult>& runs);

}  // namespace quadlab::server
