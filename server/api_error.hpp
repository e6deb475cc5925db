#pragma once
// The one error shape of the CLI and the HTTP API: {"error": {"code", "message", "field"}}.
#include <stdexcept>
#include <string>

namespace quadlab::server {

struct ApiError : std::runtime_error {
  ApiError(int status, std::string code, std::string message, std::string field = {})
      : std::runtime_error(message), status(status), code(std::move(code)), field(std::move(field)) {}

  int status;          // HTTP status: 400, 404, 405, 413, 415, 422, 429, 503
  std::string code;    // bad_json, not_found, invalid_field, ... (docs/API.md)
  std::string field;   // "controller.R[1]"; empty when no single field is at fault
};

// 422 naming the offending field, the common case.
inline ApiError invalid_field(std::string field, std::string message) {
  return ApiError(422, "invalid_field", std::move(message), std::move(field));
}

}  // namespace quadlab::server
