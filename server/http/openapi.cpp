#include "openapi.hpp"

#include <cctype>
#include <string>

#include "access_guard.hpp"
#include "api_error.hpp"
#include "route_table.hpp"
#include "version.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

json ref(std::string_view schema) { return {{"$ref", "#/components/schemas/" + std::string(schema)}}; }

json path_parameters(std::string_view path) {
  json params = json::array();
  for (std::size_t open = path.find('{'); open != std::string_view::npos; open = path.find('{', open + 1)) {
    const std::string name(path.substr(open + 1, path.find('}', open) - open - 1));
    params.push_back({{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}});
  }
  return params;
}

json success_response(const Route& r) {
  json response = {{"description", std::string(r.summary)}};
  if (r.content_type == "text/event-stream")
    response["content"]["text/event-stream"]["schema"] = {{"type", "string"}};
  else if (!r.response.empty())
    response["content"][std::string(r.content_type)]["schema"] = ref(r.response);
  if (r.csv) response["content"]["text/csv"]["schema"] = {{"type", "string"}};
  return response;
}

json error_response(std::string description) {
  return {{"description", std::move(description)}, {"content", {{"application/json", {{"schema", ref("Error")}}}}}};
}

// Whether route `r` can answer `code`: no token is asked of /api/health, and only a route that
// takes a body checks its Content-Type. Every other code may come from any route (the router,
// the connection layer and the body limit answer before the handler).
bool can_answer(const Route& r, ErrorCode code) {
  if (code == ErrorCode::unauthorized) return r.path != "/api/health";
  if (code == ErrorCode::unsupported_media_type) return !r.request.empty();
  return true;
}

// One response per status the server sends (api_error.hpp, kErrorStatuses), naming its codes;
// "default" is http_error, any other status httplib answers itself.
void add_error_responses(const Route& r, json& responses) {
  for (const ErrorStatus& e : kErrorStatuses) {
    if (e.cli_only || !can_answer(r, e.code)) continue;
    const std::string key = e.status == 0 ? "default" : std::to_string(e.status);
    std::string line = std::string(name_of(e.code)) + ": " + std::string(e.when);
    if (!responses.contains(key)) responses[key] = error_response(line);
    else responses[key]["description"] = responses[key]["description"].get<std::string>() + "; " + line;
  }
}

// Who may call (docs/API.md, "Access"): no credential on a server without a token, else the bearer
// header or the cookie that /?token= sets. /api/health never needs one.
json security(const Route& r) {
  if (r.path == "/api/health") return json::array({json::object()});
  return json::array({json::object(), {{"bearerToken", json::array()}}, {{"tokenCookie", json::array()}}});
}

// Query parameters a handler reads besides ?format, with the bounds it checks (422 naming them).
struct QueryParam {
  std::string_view path, name, description;
};
constexpr QueryParam kQueryParams[] = {
    {"/api/sessions/{id}/metrics", "steps", "score only the run's first K recorded steps"},
};

json operation(const Route& r) {
  json op = {{"summary", std::string(r.summary)},
             {"operationId", std::string(r.method) + std::string(r.path)},
             {"security", security(r)},
             {"responses", {{std::to_string(r.status), success_response(r)}}}};
  add_error_responses(r, op["responses"]);
  json params = path_parameters(r.path);
  if (r.csv)
    params.push_back({{"name", "format"}, {"in", "query"}, {"required", false},
                      {"schema", {{"type", "string"}, {"enum", {"json", "csv"}}}}});
  for (const QueryParam& q : kQueryParams)
    if (q.path == r.path)
      params.push_back({{"name", std::string(q.name)}, {"in", "query"}, {"required", false},
                        {"description", std::string(q.description)}, {"schema", {{"type", "integer"}, {"minimum", 1}}}});
  if (!params.empty()) op["parameters"] = params;
  if (!r.request.empty())
    op["requestBody"] = {{"required", false}, {"content", {{"application/json", {{"schema", ref(r.request)}}}}}};
  return op;
}

json build() {
  json paths = json::object();
  for (const Route& r : api_routes()) {
    std::string method(r.method);
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    paths[std::string(r.path)][method] = operation(r);
  }
  return {{"openapi", "3.1.0"},
          {"info",
           {{"title", "quadlab"},
            {"version", version()},
            {"description", "A planar-quadrotor control lab: LQR, TV-LQR and iLQR runs and live sessions."}}},
          {"paths", paths},
          {"components",
           {{"schemas", openapi_schemas()},
            {"securitySchemes",
             {{"bearerToken", {{"type", "http"}, {"scheme", "bearer"},
                               {"description", "quadlab serve --token T (or QUADLAB_TOKEN): Authorization: Bearer T"}}},
              {"tokenCookie", {{"type", "apiKey"}, {"in", "cookie"}, {"name", std::string(kTokenCookie)},
                               {"description", "Set by GET /?token=T (HttpOnly, SameSite=Strict), which redirects to /"}}}}}}}};
}

}  // namespace

const json& openapi_document() {
  static const json document = build();
  return document;
}

}  // namespace quadlab::server
