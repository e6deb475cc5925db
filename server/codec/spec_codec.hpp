#pragma once
// JSON ↔ quadlab::Spec, with merging and validation. The CLI and every HTTP route use these and
// nothing else to read a spec, so both give the same errors for the same input.
#include <string>

#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "api_limits.hpp"
#include "live_limits.hpp"
#include "quadlab/spec.hpp"

namespace quadlab::server {

// The full spec as JSON (docs/API.md, "The spec"); ±∞ thrust limits are written as null.
nlohmann::json spec_to_json(const Spec& spec);

// {"scenarios": [{"name", "description", "spec"}, ...]}: GET /api/scenarios and `quadlab scenarios`.
nlohmann::json scenarios_to_json();

// Reads a partial spec and merges it over `base` (objects key by key; arrays and scalars replace),
// then validates the result. Throws ApiError (422 invalid_field, naming e.g. "controller.R[1]") for
// an unknown field, a wrong type, a NaN/Inf, or a value out of range. A "scenario" other than
// base.scenario starts over from that scenario's defaults, so {"scenario": "flip"} means the flip.
Spec merge_spec(const Spec& base, const nlohmann::json& partial);

// One controller.schedule segment, read whole (not merged): from, to and Q are required, target
// defaults to the origin; fields are named under `path`. Ranges are validate()'s.
Segment segment_from_json(const nlohmann::json& v, const std::string& path);

// As merge_spec, over the defaults of partial["scenario"] (default "hover"); an unknown scenario is
// a 422 on field "scenario".
Spec spec_from_json(const nlohmann::json& partial);

// Throws ApiError naming the first invalid field of a complete spec.
void validate(const Spec& spec);

// A valid spec's share of the work one request may take (kIlqrWorkBudget): iLQR horizon ×
// max_iterations, MPC its whole run, LQR and TV-LQR 0.25 × horizon / kMaxHorizon. At most 1.
double work_share(const Spec& spec);

// The model alone (POST /api/linearize, /api/lqr): merged over the defaults, fields named under
// `path` ("model.mass").
nlohmann::json model_to_json(const ModelParams& model);
ModelParams model_from_json(const nlohmann::json& partial, const std::string& path = "model");
void validate_model(const ModelParams& model, const std::string& path = "model");

// 422 on model.dt (named under `path`) when `model` cannot be flown live at `speed`.
void validate_live(const ModelParams& model, double speed, const std::string& path = "model");
// "must be within ±1e6": the message for a state component beyond kStateLimit.
std::string within_state_range();
// x as printf's %g writes it.
std::string number_text(double x);

// That 422, for a model known to be too fast at `speed`.
ApiError too_fast_error(double speed, const std::string& path = "model");

// The bounds (kMaxHorizon, kIlqrWorkBudget, kMaxScheduleSegments...) are in api_limits.hpp.

}  // namespace quadlab::server
