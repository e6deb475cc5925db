#pragma once
// The one error shape of the CLI and the HTTP API: {"error": {"code", "message", "field"}}, with
// the error codes' one name table (docs/API.md, "Errors"; the OpenAPI Error schema lists it).
#include <stdexcept>
#include <string>

#include "quadlab/enum_names.hpp"

namespace quadlab::server {

enum class ErrorCode {
  bad_json, too_deep, bad_request, bad_input, not_found, method_not_allowed, request_timeout, length_required,
  payload_too_large, uri_too_long, unsupported_media_type, headers_too_large, invalid_field, too_many_requests,
  session_limit, stream_limit, connection_limit, internal, http_error, unauthorized, forbidden,
};

struct ApiError : std::runtime_error {
  ApiError(int status, ErrorCode code, std::string message, std::string field = {})
      : std::runtime_error(message), status(status), code(code), field(std::move(field)) {}

  int status;          // HTTP status: 400, 401, 403, 404, 405, 413, 415, 422, 429, 503
  ErrorCode code;
  std::string field;   // "controller.R[1]"; empty when no single field is at fault
};

// 422 naming the offending field, the common case.
inline ApiError invalid_field(std::string field, std::string message) {
  return ApiError(422, ErrorCode::invalid_field, std::move(message), std::move(field));
}

}  // namespace quadlab::server

template <>
struct quadlab::EnumNames<quadlab::server::ErrorCode> {
  static constexpr std::array<std::string_view, 21> names{
      "bad_json", "too_deep", "bad_request", "bad_input", "not_found", "method_not_allowed", "request_timeout",
      "length_required", "payload_too_large", "uri_too_long", "unsupported_media_type", "headers_too_large",
      "invalid_field", "too_many_requests", "session_limit", "stream_limit", "connection_limit", "internal",
      "http_error", "unauthorized", "forbidden"};
};
