#include "openapi.hpp"

#include <cctype>
#include <string>

#include "access_guard.hpp"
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

// Who may call (docs/API.md, "Access"): no credential on a server without a token, else the bearer
// header or the cookie that /?token= sets. /api/health never needs one.
json security(const Route& r) {
  if (r.path == "/api/health") return json::array({json::object()});
  return json::array({json::object(), {{"bearerToken", json::array()}}, {{"tokenCookie", json::array()}}});
}

json operation(const Route& r) {
  json op = {{"summary", std::string(r.summary)},
             {"operationId", std::string(r.method) + std::string(r.path)},
             {"security", security(r)},
             {"responses",
              {{std::to_string(r.status), success_response(r)},
               {"403", error_response("Host is not a name of this server, or (POST, PATCH, DELETE, WebSocket "
                                      "upgrades) Origin is another site's: code forbidden, field Host or Origin")},
               {"default", error_response("An error: 400, 404, 405, 411, 413, 415, 422, 429 or 503 (docs/API.md)")}}}};
  if (r.path != "/api/health")
    op["responses"]["401"] = error_response("The server has a token and the request did not carry it: code "
                                            "unauthorized, field Authorization");
  if (!r.request.empty())
    op["responses"]["415"] = error_response("A Content-Type other than application/json, even with an empty body: "
                                            "code unsupported_media_type, field Content-Type");
  json params = path_parameters(r.path);
  if (r.csv)
    params.push_back({{"name", "format"}, {"in", "query"}, {"required", false},
                      {"schema", {{"type", "string"}, {"enum", {"json", "csv"}}}}});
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
  return {{"openapi", "3.0.3"},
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
