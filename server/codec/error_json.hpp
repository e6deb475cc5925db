#pragma once
// The error shape as JSON: {"error": {"code", "message", "field"}}, field null when empty.
#include <nlohmann/json.hpp>

#include "api_error.hpp"

namespace quadlab::server {

inline nlohmann::json error_to_json(const ApiError& e) {
  using nlohmann::json;
  return {{"error",
           {{"code", name_of(e.code)}, {"message", e.what()}, {"field", e.field.empty() ? json(nullptr) : json(e.field)}}}};
}

}  // namespace quadlab::server
