// The error shape for what is not a validation error: unknown routes, wrong methods, bodies that
// are too large (chunked too), not JSON, or not valid JSON. The server stays up after each.
#include <fstream>
#include <future>
#include <iostream>

#include "raw_http.hpp"
#include "route_table.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

// "/api/sessions/{id}/commands" → "/api/sessions/nope/commands"
std::string concrete_path(std::string_view pattern) {
  std::string path(pattern);
  for (auto open = path.find('{'); open != std::string::npos; open = path.find('{'))
    path.replace(open, path.find('}') - open + 1, "nope");
  return path;
}

void expect_healthy(httplib::Client& cli) {
  const auto res = cli.Get("/api/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST_F(ServerTest, UnknownApiRoutesAre404) {
  for (const char* path : {"/api", "/api/", "/api/nope", "/api/health/x", "/api/scenarios/hover/x", "/api/sessions/a/b"})
    expect_error(cli_.Get(path), 404, "not_found", nullptr);
  expect_error(post_json(cli_, "/api/nope", json::object()), 404, "not_found", nullptr);
}

TEST_F(ServerTest, UnknownScenarioIs404) {
  expect_error(cli_.Get("/api/scenarios/nope"), 404, "not_found", nullptr);
}

TEST_F(ServerTest, WrongMethodIs405WithAllow) {
  struct Case {
    const char* method;
    const char* path;
    const char* allow;
  };
  const Case cases[] = {
      {"POST", "/api/health", "GET"},
      {"DELETE", "/api/runs", "POST"},
      {"GET", "/api/runs", "POST"},
      {"PUT", "/api/sessions/abc", "GET, PATCH, DELETE"},
      {"GET", "/api/sessions", "POST"},
      {"PATCH", "/api/openapi.json", "GET"},
      {"OPTIONS", "/api/lqr", "POST"},
  };
  for (const Case& c : cases) {
    httplib::Request req;
    req.method = c.method;
    req.path = c.path;
    const auto res = cli_.send(req);
    expect_error(res, 405, "method_not_allowed", nullptr);
    EXPECT_EQ(res->get_header_value("Allow"), c.allow) << c.method << " " << c.path;
  }
}

TEST_F(ServerTest, NotJsonIs415) {
  expect_error(cli_.Post("/api/runs", "horizon=10", "application/x-www-form-urlencoded"), 415,
               "unsupported_media_type", "Content-Type");
  expect_error(cli_.Post("/api/lqr", "{}", "text/plain"), 415, "unsupported_media_type", "Content-Type");
}

TEST_F(ServerTest, JsonContentTypeMayCarryParameters) {
  const auto res = cli_.Post("/api/runs", R"({"horizon": 5})", "Application/JSON; charset=utf-8");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
}

TEST_F(ServerTest, InvalidJsonIs400) {
  for (const char* body : {"{", "{\"horizon\": }", "[1, 2,]", "nul", "{\"a\": 1} trailing", "\xff\xfe"})
    expect_error(cli_.Post("/api/runs", body, "application/json"), 400, "bad_json", nullptr);
  expect_healthy(cli_);
}

TEST_F(ServerTest, DeeplyNestedJsonDoesNotCrash) {
  const std::string deep = std::string(400000, '[') + std::string(400000, ']');
  const auto res = cli_.Post("/api/runs", deep, "application/json");
  expect_error(res, 400, "too_deep", nullptr);  // past kMaxJsonDepth, before any field reader
  expect_healthy(cli_);
}

TEST_F(ServerTest, BodyOverOneMebibyteIs413) {
  const std::string big = "{\"horizon\": 5, \"pad\": \"" + std::string(2 << 20, 'x') + "\"}";
  expect_error(cli_.Post("/api/runs", big, "application/json"), 413, "payload_too_large", nullptr);
  expect_healthy(cli_);
}

// Routes with plain handlers get httplib's own Content-Length check, in the same error shape.
TEST_F(ServerTest, BodyOverOneMebibyteIs413OnEveryBodyRoute) {
  const std::string big = "{\"pad\": \"" + std::string(2 << 20, 'x') + "\"}";
  for (const server::Route& route : server::api_routes()) {
    if (route.request.empty()) continue;
    httplib::Request req;
    req.method = std::string(route.method);
    req.path = concrete_path(route.path);
    req.body = big;
    req.set_header("Content-Type", "application/json");
    httplib::Client cli = server_.client();
    expect_error(cli.send(req), 413, "payload_too_large", nullptr);
  }
  expect_healthy(cli_);
}

// At the socket, since httplib's client never reads a body after a HEAD.
TEST_F(ServerTest, HeadOfAnApiGetHasNoBody) {
  const RawResponse get = raw_get(server_.port(), "/api/health");
  const RawResponse head = raw_head(server_.port(), "/api/health");
  ASSERT_EQ(get.status, 200);
  ASSERT_FALSE(get.body.empty());
  EXPECT_EQ(head.status, 200);
  EXPECT_TRUE(head.closed) << "Connection: close was asked for";
  EXPECT_EQ(head.body, "") << "bytes after the head of a HEAD response";
  EXPECT_EQ(raw_header(head, "Content-Type"), "application/json");
  EXPECT_EQ(raw_header(head, "Content-Length"), std::to_string(get.body.size()));
}

// cpp-httplib 0.11.4 does not apply set_payload_max_length to chunked bodies; bounded() does.
TEST_F(ServerTest, ChunkedBodyOverOneMebibyteIs413) {
  const std::size_t total = 6 << 20;  // 6 MiB in 64 KiB chunks
  const std::string chunk(64 << 10, ' ');
  const auto res = cli_.Post(
      "/api/runs",
      [&](std::size_t offset, httplib::DataSink& sink) {
        if (offset >= total) {
          sink.done();
          return true;
        }
        return sink.write(chunk.data(), chunk.size());
      },
      "application/json");
  expect_error(res, 413, "payload_too_large", nullptr);
  httplib::Client fresh = server_.client();
  expect_healthy(fresh);
}

TEST_F(ServerTest, SmallChunkedBodyIsRead) {
  const std::string body = R"({"horizon": 7})";
  const auto res = cli_.Post(
      "/api/runs",
      [&](std::size_t offset, httplib::DataSink& sink) {
        if (offset == 0) sink.write(body.data(), body.size());
        else sink.done();
        return true;
      },
      "application/json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(body_json(res)["t"].size(), 8u);
}

// Routes registered without bounded() would buffer a chunked body whole; they refuse it instead.
TEST_F(ServerTest, ChunkedBodiesOnUnboundedRoutesAre411) {
  for (const server::Route& route : server::api_routes()) {
    if (route.request.empty() || route.bounded_body) continue;
    const std::string path = concrete_path(route.path);
    const RawResponse res = raw_request(server_.port(), std::string(route.method) + " " + path +
                                                            " HTTP/1.1\r\n" + test_host() + "Connection: close\r\nContent-Type: application/json\r\n"
                                                            "Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n");
    EXPECT_EQ(res.status, 411) << route.method << " " << path;
    EXPECT_NE(res.body.find("length_required"), std::string::npos) << res.body;
  }
}

// A chunked body in 3 chunks (so a reader that took only the first would see bad JSON).
std::string chunked_request(const std::string& path, const std::string& body) {
  std::string request = "POST " + path + " HTTP/1.1\r\n" + test_host() + "Connection: close\r\n"
                        "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n";
  const std::size_t third = body.size() / 3 + 1;
  for (std::size_t at = 0; at < body.size(); at += third) {
    const std::string piece = body.substr(at, third);
    char size[32];
    std::snprintf(size, sizeof size, "%zx\r\n", piece.size());
    request += size + piece + "\r\n";
  }
  return request + "0\r\n\r\n";
}

// compare is a bounded-body route (a comparison document is as big as a spec, and more): a chunked
// body is read under the 1 MiB limit, as for runs, not refused with 411 (issue 29).
TEST_F(ServerTest, CompareReadsAChunkedBody) {
  const std::string body = R"({"base": {"horizon": 20}, "variants": [{"name": "LQR", "patch": {}},)"
                           R"( {"name": "iLQR", "patch": {"controller": {"type": "ilqr"}}}]})";
  const RawResponse res = raw_request(server_.port(), chunked_request("/api/compare", body));
  ASSERT_EQ(res.status, 200) << res.body;
  const json answer = json::parse(res.body);
  ASSERT_EQ(answer["table"].size(), 2u);
  EXPECT_EQ(answer["table"][1]["name"], "iLQR");
}

// docs/API.md names the routes that read chunked bodies; they are the table's bounded routes.
TEST(ApiDoc, ChunkedBodyRoutesAreTheBoundedOnes) {
  std::ifstream file(QUADLAB_API_DOC);
  const std::string api_md((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::size_t from = api_md.find("Bodies are limited to 1 MiB.");
  const std::size_t to = api_md.find("read chunked", from);
  ASSERT_NE(to, std::string::npos) << "docs/API.md: no \"Bodies are limited ... read chunked\" sentence";
  const std::string sentence = api_md.substr(from, to - from);
  for (const server::Route& route : server::api_routes()) {
    if (route.request.empty()) continue;
    std::string path(route.path);
    path.push_back('`');
    const bool listed = sentence.find(std::string(1, '`').append(path)) != std::string::npos ||
                        sentence.find(std::string("`POST ").append(path)) != std::string::npos;
    EXPECT_EQ(listed, route.bounded_body) << route.method << " " << route.path << " in: " << sentence;
  }
}

// Garbage gets a 4xx status line promptly, or a prompt close with nothing sent: a server that hung
// on it would run into the client's read timeout, far longer than the bound. (After a 4xx the
// connection may stay open for keep-alive; the bound is on the answer, not on the close.) They go
// at once, so the bound is for each of them, not their sum.
TEST_F(ServerTest, GarbageRequestsGetA4xxOrAPromptClose) {
  constexpr int kClientTimeoutS = 30;
  constexpr auto kPrompt = std::chrono::milliseconds(8000);  // httplib's 5 s read timeout, plus slack
  const std::vector<std::string> requests = {
      "\r\n\r\n", "GET\r\n\r\n", "NOT A REQUEST\r\n\r\n", "GET / HTTP/9.9\r\n\r\n",
      "POST /api/runs HTTP/1.1\r\nContent-Length: -5\r\n\r\n",
      "POST /api/runs HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n",
      "POST /api/runs HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n"};
  std::vector<std::future<RawResponse>> answers;
  for (const std::string& request : requests)
    answers.push_back(std::async(std::launch::async, [&, request] { return raw_request(server_.port(), request, kClientTimeoutS); }));
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const RawResponse res = answers[i].get();
    const std::string what = testing::PrintToString(requests[i]);
    std::cout << what << " → " << res.status << " after " << res.first_byte.count() << " ms, "
              << (res.closed ? "closed" : "timed out") << " after " << res.elapsed.count() << " ms\n";
    if (res.status != 0) {
      EXPECT_GE(res.status, 400) << what;
      EXPECT_LT(res.status, 500) << what;
      EXPECT_LT(res.first_byte, kPrompt) << what << ": the answer came late";
    } else {
      EXPECT_TRUE(res.head.empty()) << what << " got bytes that are not a status line: " << res.head;
      EXPECT_TRUE(res.closed) << what << ": no answer and no close within " << kClientTimeoutS << " s";
      EXPECT_LT(res.elapsed, kPrompt) << what << ": the close came late";
    }
  }
  expect_healthy(cli_);
}

}  // namespace
}  // namespace quadlab::test
