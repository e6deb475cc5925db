#include "http_util.hpp"

#include <algorithm>
#include <cctype>

#include "json_parse.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// An oversized upload is read on (and thrown away) up to this much, so that the client, which
// writes its whole body before it reads, gets to see the 413; past it the connection is dropped.
constexpr std::size_t kDrainBytes = 16 * kMaxBodyBytes;

// "Application/JSON; charset=utf-8" → "application/json".
std::string media_type(const std::string& content_type) {
  std::string t = content_type.substr(0, content_type.find(';'));
  t.erase(std::remove_if(t.begin(), t.end(), [](unsigned char c) { return std::isspace(c); }), t.end());
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  return t;
}

ApiError too_large() {
  return ApiError(ErrorCode::payload_too_large, "the request body is over " + std::to_string(kMaxBodyBytes) + " bytes");
}

}  // namespace

bool is_json_media(const std::string& content_type) { return media_type(content_type) == "application/json"; }

ApiError not_json(const std::string& content_type) {
  const std::string type = media_type(content_type);
  return ApiError(ErrorCode::unsupported_media_type,
                  "the body must be application/json" + (type.empty() ? std::string() : ", not " + type), "Content-Type");
}

bool wants_csv(const httplib::Request& req) {
  if (req.has_param("format")) {
    const std::string format = req.get_param_value("format");
    if (format == "csv") return true;
    if (format != "json") throw invalid_field("format", "must be json or csv");
    return false;
  }
  return req.get_header_value("Accept").find("text/csv") != std::string::npos;
}

json read_json_body(const httplib::Request& req) {
  if (req.body.size() > kMaxBodyBytes) throw too_large();
  if (req.body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  if (!is_json_media(req.get_header_value("Content-Type"))) throw not_json(req.get_header_value("Content-Type"));
  return parse_json(req.body);
}

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  // Replacement characters rather than an exception for invalid UTF-8 echoed from a request.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, const ApiError& error) {
  send_json(res, error_to_json(error), error.status);
}

httplib::Server::HandlerWithContentReader bounded(httplib::Server::Handler handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res,
                                        const httplib::ContentReader& reader) {
    std::string body;
    std::size_t seen = 0;
    const bool complete = reader([&](const char* data, std::size_t n) {
      seen += n;
      if (seen <= kMaxBodyBytes) body.append(data, n);
      return seen <= kDrainBytes;
    });
    // httplib itself answers 413 (res.status) for a Content-Length over set_payload_max_length.
    if (seen > kMaxBodyBytes || res.status == 413) {
      res.set_header("Connection", "close");
      return send_error(res, too_large());
    }
    if (!complete) {
      res.set_header("Connection", "close");
      return send_error(res, ApiError(ErrorCode::bad_request, "the request body could not be read"));
    }
    httplib::Request with_body = req;  // `matches` still points into req.path, which outlives this call
    with_body.body = std::move(body);
    handler(with_body, res);
  };
}

}  // namespace quadlab::server
