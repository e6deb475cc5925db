#pragma once
// Small helpers every route uses: reading a JSON body under the size limit, and writing JSON and
// errors in the one shape.
#include <cstddef>

#include "httplib_include.hpp"
#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "error_json.hpp"
#include "json_parse.hpp"
#include "solve_gate.hpp"

namespace quadlab::server {

inline constexpr std::size_t kMaxBodyBytes = kMaxDocumentBytes;  // enforced for chunked uploads too

// Parses the request body as JSON. Throws ApiError 413 (over kMaxBodyBytes), 415 (a body whose
// Content-Type is not application/json) or 400 (not valid JSON). An empty body reads as {}.
nlohmann::json read_json_body(const httplib::Request& req);

// Is this Content-Type application/json (any case, any parameters)?
bool is_json_media(const std::string& content_type);
// 415 naming Content-Type.
ApiError not_json(const std::string& content_type);

// CSV when asked by ?format=csv or by an Accept header that names text/csv; ?format=json forces
// JSON. Throws ApiError 422 on field "format" for any other format.
bool wants_csv(const httplib::Request& req);

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);
void send_error(httplib::Response& res, const ApiError& error);

// Register POST/PUT/PATCH/DELETE routes through this: it reads the body through httplib's
// ContentReader and keeps at most kMaxBodyBytes, answering 413 beyond (cpp-httplib 0.11.4 applies
// set_payload_max_length to Content-Length bodies only and would buffer a chunked upload whole).
// `handler` then sees req.body as usual.
//   server.Post("/api/runs", bounded([](const httplib::Request& req, httplib::Response& res) {...}));
httplib::Server::HandlerWithContentReader bounded(httplib::Server::Handler handler);

// Retry-After of a 429 for a full table (sessions, sweeps): their slots free in seconds, not ms.
inline constexpr const char* kRetryAfterSeconds = "5";

// A solve that found no slot in the gate: 429 with Retry-After: 1.
inline void require_slot(const SolveGate::Slot& slot, const SolveGate& gate, httplib::Response& res) {
  if (slot.ok()) return;
  res.set_header("Retry-After", "1");
  throw ApiError(ErrorCode::too_many_requests, gate.busy_message());
}

// Runs handler, turning ApiError (and any other exception, as a 500) into the error shape.
template <class Handler>
void guarded(httplib::Response& res, Handler&& handler) {
  try {
    handler();
  } catch (const ApiError& e) {
    send_error(res, e);
  } catch (const nlohmann::json::exception& e) {
    send_error(res, ApiError(ErrorCode::bad_json, e.what()));
  } catch (const std::exception& e) {
    send_error(res, ApiError(ErrorCode::internal, e.what()));
  }
}

}  // namespace quadlab::server
