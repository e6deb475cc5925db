#pragma once
// The one error shape of the CLI and the HTTP API: {"error": {"code", "message", "field"}}, with
// the error codes' one name table and their one status table (docs/API.md, "Errors", which a test
// checks against it; the OpenAPI Error schema and responses are made from it).
#include <array>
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
  // The status is the code's (kErrorStatuses, below).
  ApiError(ErrorCode code, std::string message, std::string field = {});
  // A status known only at run time (what httplib answered itself), or an error passed on
  // unchanged under another field.
  ApiError(int status, ErrorCode code, std::string message, std::string field = {})
      : std::runtime_error(message), status(status), code(code), field(std::move(field)) {}

  int status;          // HTTP status: the code's in kErrorStatuses, but for what httplib answered
  ErrorCode code;
  std::string field;   // "controller.R[1]"; empty when no single field is at fault
};

// Each code's HTTP status, said once. By status, as docs/API.md's "Errors" table.
struct ErrorStatus {
  ErrorCode code;
  int status;            // 0: http_error, whatever other status the HTTP library answers itself
  bool cli_only;         // never sent by the server (docs: "—")
  bool bare;             // the code the server gives `status` when only the status is known
  std::string_view when;
};

inline constexpr std::array<ErrorStatus, 21> kErrorStatuses{{
    {ErrorCode::bad_json, 400, false, false, "the body is not valid JSON"},
    {ErrorCode::too_deep, 400, false, false, "a JSON value nests deeper than 32 levels"},
    {ErrorCode::bad_request, 400, false, true, "the request could not be read, or its framing is ambiguous"},
    {ErrorCode::unauthorized, 401, false, false, "the server has a token and the request did not carry it (field Authorization)"},
    {ErrorCode::forbidden, 403, false, false,
     "Host is not a name of this server, or (POST, PATCH, DELETE, WebSocket upgrades) Origin is another site's "
     "(field Host or Origin)"},
    {ErrorCode::not_found, 404, false, true, "unknown route, scenario, session or sweep"},
    {ErrorCode::method_not_allowed, 405, false, false, "known path, wrong method (see Allow)"},
    {ErrorCode::request_timeout, 408, false, false, "the request did not arrive within 10 s of its first byte"},
    {ErrorCode::length_required, 411, false, false, "a chunked body on a route that needs a Content-Length"},
    {ErrorCode::payload_too_large, 413, false, true, "the body is over 1 MiB"},
    {ErrorCode::uri_too_long, 414, false, true, "the request line is over 8 KiB"},
    {ErrorCode::unsupported_media_type, 415, false, false, "a Content-Type other than application/json, even with an empty body (field Content-Type)"},
    {ErrorCode::invalid_field, 422, false, false, "a value is out of range, of the wrong type, or unknown"},
    {ErrorCode::too_many_requests, 429, false, false, "too many solves or sweeps at once (see Retry-After)"},
    {ErrorCode::headers_too_large, 431, false, false, "the request line and headers are over 32 KiB, or over 100 headers"},
    {ErrorCode::internal, 500, false, true, "a bug: the message says what failed"},
    {ErrorCode::session_limit, 503, false, false, "the live-session limit is reached (see Retry-After)"},
    {ErrorCode::stream_limit, 503, false, false, "too many event streams (see Retry-After)"},
    {ErrorCode::connection_limit, 503, false, false, "too many open connections"},
    {ErrorCode::http_error, 0, false, false, "any other status the HTTP library answers itself"},
    {ErrorCode::bad_input, 400, true, false, "CLI only: a file that cannot be read or written"},
}};

constexpr const ErrorStatus& error_status(ErrorCode code) {
  for (const ErrorStatus& e : kErrorStatuses)
    if (e.code == code) return e;
  throw std::logic_error("ErrorCode missing from kErrorStatuses");  // a compile error where constant-evaluated
}

// The code of a status the server knows nothing more about (httplib answered it itself).
constexpr ErrorCode code_of_bare_status(int status) {
  for (const ErrorStatus& e : kErrorStatuses)
    if (e.bare && e.status == status) return e.code;
  return status >= 500 ? ErrorCode::internal : ErrorCode::http_error;
}

inline ApiError::ApiError(ErrorCode code, std::string message, std::string field)
    : ApiError(error_status(code).status, code, std::move(message), std::move(field)) {}

// 422 naming the offending field, the common case.
inline ApiError invalid_field(std::string field, std::string message) {
  return ApiError(ErrorCode::invalid_field, std::move(message), std::move(field));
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

namespace quadlab::server {

constexpr bool every_code_has_one_status() {
  for (std::size_t i = 0; i < EnumNames<ErrorCode>::names.size(); ++i) {
    int rows = 0;
    for (const ErrorStatus& e : kErrorStatuses) rows += static_cast<std::size_t>(e.code) == i ? 1 : 0;
    if (rows != 1) return false;
  }
  return true;
}
static_assert(every_code_has_one_status(), "kErrorStatuses: each ErrorCode exactly once");

}  // namespace quadlab::server
