#pragma once
// Every API route, once: its method, path, handler and contract. App registers the handlers from
// this table, answers 404/405 (with Allow) from it before httplib routes a request, and the
// OpenAPI document is generated from it, so a path is written here and nowhere else.
#include <string>
#include <string_view>
#include <vector>

#include "route_context.hpp"

namespace quadlab::server {

struct Route {
  std::string_view method;        // GET, POST, PATCH, DELETE
  std::string_view path;          // OpenAPI template, e.g. /api/sessions/{id}
  std::string_view summary;
  std::string_view request;       // components/schemas name of the JSON body; empty: no body
  std::string_view response;      // components/schemas name of the success body; empty: none
  int status = 200;               // success status
  std::string_view content_type;  // of the success body: application/json, text/event-stream
  bool bounded_body = false;      // registered through bounded(): chunked bodies are read under the limit
  RouteHandler handler = nullptr;
  bool csv = false;               // also answers text/csv, to ?format=csv or Accept: text/csv
};

const std::vector<Route>& api_routes();

// Does `path` match the template ("{x}" matches one non-empty segment)?
bool path_matches(std::string_view pattern, std::string_view path);

// The route for this method and path, or nullptr.
const Route* find_route(std::string_view method, std::string_view path);

// The methods the table has for `path`, in table order ("GET, PATCH, DELETE"); empty if none.
std::string allowed_methods(std::string_view path);

// The httplib regex of a template: "/api/sessions/{id}" → "/api/sessions/([^/]+)".
std::string route_regex(std::string_view pattern);

// The path of the route served by `handler`, its one {parameter} filled with `value`:
// route_path(get_session, "s1") → "/api/sessions/s1".
std::string route_path(RouteHandler handler, std::string_view value);

// Registers every route of the table on `server`, each handler wrapped in the error shape.
void register_api_routes(httplib::Server& server, RouteContext& context);

}  // namespace quadlab::server
