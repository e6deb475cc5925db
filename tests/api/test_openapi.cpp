// GET /api/openapi.json hangs together: every $ref resolves, and every documented route answers
// (none falls through to "no route" or 405). Whether the document describes what the server really
// sends is checked against real responses with a JSON-Schema validator: tests/e2e/openapi.test.mjs.
#include <fstream>
#include <functional>
#include <iterator>

#include "api_error.hpp"
#include "route_table.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

json fetch_document(httplib::Client& cli) {
  const auto res = cli.Get("/api/openapi.json");
  EXPECT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  return body_json(res);
}

TEST_F(ServerTest, OpenApiRefsResolve) {
  const json doc = fetch_document(cli_);
  const json& schemas = doc["components"]["schemas"];
  std::function<void(const json&)> walk = [&](const json& j) {
    if (j.is_object()) {
      if (j.contains("$ref")) {
        const std::string ref = j["$ref"];
        const std::string prefix = "#/components/schemas/";
        ASSERT_EQ(ref.rfind(prefix, 0), 0u) << ref;
        EXPECT_TRUE(schemas.contains(ref.substr(prefix.size()))) << ref;
      }
      for (const auto& [key, value] : j.items()) walk(value);
    } else if (j.is_array()) {
      for (const json& value : j) walk(value);
    }
  };
  walk(doc);
}

// A route answers when something other than the router's fallbacks speaks: not 405, and not the
// "no route" 404 that httplib gives a path no handler is registered for.
TEST_F(ServerTest, EveryDocumentedRouteAnswers) {
  for (const server::Route& r : server::api_routes()) {
    std::string path(r.path);
    if (const auto open = path.find('{'); open != std::string::npos)
      path.replace(open, path.find('}') - open + 1, r.path.find("scenarios") != std::string_view::npos ? "hover" : "nope");
    httplib::Request req;
    req.method = std::string(r.method);
    req.path = path;
    if (!r.request.empty()) {
      req.body = "{}";
      req.set_header("Content-Type", "application/json");
    }
    int stream_status = 0;
    if (r.content_type == "text/event-stream") {
      // An open stream never ends: stop after the head when it is a 200, read the body otherwise.
      req.response_handler = [&](const httplib::Response& head) {
        stream_status = head.status;
        return head.status != 200;
      };
    }
    const auto res = cli_.send(req);
    if (stream_status == 200) continue;
    ASSERT_TRUE(res) << r.method << " " << path;
    EXPECT_NE(res->status, 405) << r.method << " " << path;
    if (res->status == 404) {
      EXPECT_EQ(res->body.find("no route"), std::string::npos) << r.method << " " << path << ": " << res->body;
    }
  }
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

// Each error code is named once, in api_error.hpp's table; the schema and the docs must agree.
TEST_F(ServerTest, EveryErrorCodeIsInTheSchemaAndTheDocs) {
  const json doc = fetch_document(cli_);
  const json& listed = doc["components"]["schemas"]["Error"]["properties"]["error"]["properties"]["code"]["enum"];
  std::ifstream file(QUADLAB_API_DOC);
  const std::string api_md((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(api_md.empty()) << QUADLAB_API_DOC;
  std::size_t n = 0;
  for (std::string_view name : names_of<server::ErrorCode>()) {
    EXPECT_EQ(listed.at(n++), std::string(name));
    std::string quoted(1, '`');
    quoted.append(name).push_back('`');
    EXPECT_NE(api_md.find(quoted), std::string::npos) << name << " is not in docs/API.md";
  }
  EXPECT_EQ(listed.size(), n);
}

}  // namespace
}  // namespace quadlab::test
