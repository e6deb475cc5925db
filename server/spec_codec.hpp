#pragma once
// JSON ↔ quadlab::Spec, with merging and validation. The CLI and every HTTP route use these and
// nothing else to read a spec, so both give the same errors for the same input.
#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "quadlab/spec.hpp"

namespace quadlab::server {

// The full spec as JSON (docs/API.md, "The spec"); ±∞ thrust limits are written as null.
nlohmann::json spec_to_json(const Spec& spec);

// Reads a partial spec and merges it over `base` (objects key by key; arrays and scalars replace),
// then validates the result. Throws ApiError (422 invalid_field, naming e.g. "controller.R[1]") for
// an unknown field, a wrong type, a NaN/Inf, or a value out of range.
Spec merge_spec(const Spec& base, const nlohmann::json& partial);

// As merge_spec, over the defaults of partial["scenario"] (default "hover"); an unknown scenario is
// a 422 on field "scenario".
Spec spec_from_json(const nlohmann::json& partial);

// Throws ApiError naming the first invalid field of a complete spec.
void validate(const Spec& spec);

}  // namespace quadlab::server
