// A server safe to share (issue 25): each of the issue's four repros, tried as an attacker would.
//  1. DNS rebinding: a Host that is not one of the server's names.
//  2. Another website's requests: simple (no preflight) bodies, and a foreign Origin.
//  3. Guessable ids.
//  4. A credential: the token, by header and by the cookie /?token= sets.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <string>
#include <vector>

#include "raw_http.hpp"
#include "raw_socket.hpp"
#include "server_fixture.hpp"
#include "session_helpers.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;
using Strings = std::vector<std::string>;

std::string own_host(const TestServer& s) { return "127.0.0.1:" + std::to_string(s.port()); }

// --- 1. Host -------------------------------------------------------------------------------------

TEST_F(ServerTest, AForeignHostIsRefusedOnEveryKindOfRoute) {
  const httplib::Headers evil = {{"Host", "evil.example:" + std::to_string(server_.port())}};
  expect_error(cli_.Get("/api/scenarios", evil), 403, "forbidden", "Host");
  expect_error(cli_.Get("/", evil), 403, "forbidden", "Host");  // static files too
  expect_error(cli_.Post("/api/sessions", evil, "{}", "application/json"), 403, "forbidden", "Host");
  EXPECT_EQ(server_.app().sessions().size(), 0u);
  // A rebinding page keeps the port but not the name; the right name on another port is no better.
  expect_error(cli_.Get("/api/health", {{"Host", "127.0.0.1:1"}}), 403, "forbidden", "Host");
  expect_error(cli_.Get("/api/health", {{"Host", "localhost"}}), 403, "forbidden", "Host");  // port 80
}

TEST_F(ServerTest, ARequestWithoutHostIsRefused) {
  const RawResponse res = raw_request(server_.port(), "GET /api/health HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(res.status, 403) << res.head;
  EXPECT_NE(res.body.find("\"field\":\"Host\""), std::string::npos) << res.body;
}

TEST_F(ServerTest, TheLoopbackNamesWithTheBoundPortAreServed) {
  const std::string port = std::to_string(server_.port());
  for (const std::string& host : Strings{"127.0.0.1:" + port, "localhost:" + port, "LocalHost:" + port, "[::1]:" + port}) {
    const auto res = cli_.Get("/api/health", {{"Host", host}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << host << ": " << res->body;
  }
}

TEST(Security, AllowedHostsAreServedWithTheirPortOrAnyPort) {
  auto config = TestServer::default_config();
  config.access.allow_hosts = {"quadlab.example", "proxy.example:8443"};
  TestServer server(config);
  httplib::Client cli = server.client();
  for (const std::string& host : Strings{"quadlab.example", "QUADLAB.example:9", "proxy.example:8443"}) {
    const auto res = cli.Get("/api/health", {{"Host", host}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << host;
  }
  for (const std::string& host : Strings{"proxy.example", "proxy.example:8444", "sub.quadlab.example", "quadlab.example.evil"})
    expect_error(cli.Get("/api/health", {{"Host", host}}), 403, "forbidden", "Host");
}

// --- 2. Other websites -----------------------------------------------------------------------------

// A form or a no-cors fetch sends these without a preflight, and an empty body too.
TEST_F(ServerTest, ASimpleRequestBodyIsRefusedEvenWhenEmpty) {
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"}) {
    for (const char* path : {"/api/sessions", "/api/runs", "/api/lqr", "/api/compare", "/api/sweeps"})
      expect_error(cli_.Post(path, "", type), 415, "unsupported_media_type", "Content-Type");
  }
  EXPECT_EQ(server_.app().sessions().size(), 0u);
  // A script that sends no body and no Content-Type still works (curl -X POST).
  const auto res = cli_.Post("/api/sessions");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 201) << res->body;
}

TEST_F(ServerTest, AForeignOriginCannotFillTheSessionTable) {
  const json body = {{"spec", json::object()}};
  for (int i = 0; i < 40; ++i)
    expect_error(cli_.Post("/api/sessions", {{"Origin", "https://evil.example"}}, body.dump(), "application/json"), 403,
                 "forbidden", "Origin");
  EXPECT_EQ(server_.app().sessions().size(), 0u);
  // The page the server itself served, and clients that send no Origin, are served as before.
  const auto own = cli_.Post("/api/sessions", {{"Origin", "http://" + own_host(server_)}}, body.dump(), "application/json");
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 201) << own->body;
  EXPECT_FALSE(own->has_header("Access-Control-Allow-Origin"));
  EXPECT_TRUE(create_session(cli_).is_object());
}

TEST_F(ServerTest, AForeignOriginCannotChangeOrDeleteASession) {
  const std::string id = create_session(cli_)["id"];
  const std::string path = session_path(id);
  const std::string other_port = "http://127.0.0.1:" + std::to_string(server_.port() + 1);
  for (const std::string& origin : Strings{"https://evil.example", "null", other_port, "http://localhost"}) {
    const httplib::Headers h = {{"Origin", origin}};
    expect_error(cli_.Patch(path.c_str(), h, R"({"speed": 2})", "application/json"), 403, "forbidden", "Origin");
    expect_error(cli_.Post((path + "/commands").c_str(), h, R"({"action": "pause"})", "application/json"), 403,
                 "forbidden", "Origin");
    expect_error(cli_.Delete(path.c_str(), h), 403, "forbidden", "Origin");
  }
  EXPECT_EQ(get_view(cli_, id)["speed"], 1.0);
  // Reading carries no CORS grant, so a foreign page cannot see the answer; it is served.
  const auto read = cli_.Get(path.c_str(), {{"Origin", "https://evil.example"}});
  ASSERT_TRUE(read);
  EXPECT_EQ(read->status, 200);
  EXPECT_FALSE(read->has_header("Access-Control-Allow-Origin"));
}

// Browsers apply no CORS to WebSockets, so every upgrade's Origin is checked.
TEST_F(ServerTest, AWebSocketUpgradeFromAForeignOriginIsRefused) {
  const std::string id = create_session(cli_)["id"];
  RawSocket s(server_.port());
  ASSERT_TRUE(s.send("GET " + session_path(id) + "/events HTTP/1.1\r\nHost: " + own_host(server_) + "\r\n" + test_auth() +
                     "Upgrade: websocket\r\nConnection: Upgrade\r\nOrigin: https://evil.example\r\n\r\n"));
  s.read_until("\"}}", std::chrono::seconds(5));  // the end of an error body (a stream would never end)
  EXPECT_EQ(s.status(), 403) << s.received().substr(0, 300);
  EXPECT_NE(s.received().find("\"field\":\"Origin\""), std::string::npos) << s.received().substr(0, 300);
}

// --- 3. Ids --------------------------------------------------------------------------------------

TEST_F(ServerTest, SessionAndSweepIdsCarry128RandomBits) {
  const std::string session = create_session(cli_)["id"];
  EXPECT_TRUE(std::regex_match(session, std::regex("s[0-9a-f]{32}"))) << session;
  const json sweep = {{"base", {{"scenario", "hover"}, {"horizon", 10}}}, {"seeds", 1}};
  const auto res = post_json(cli_, "/api/sweeps", sweep);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 202) << res->body;
  const std::string id = body_json(res)["id"];
  EXPECT_TRUE(std::regex_match(id, std::regex("w[0-9a-f]{32}"))) << id;
}

// --- 4. The token --------------------------------------------------------------------------------

class TokenTest : public ::testing::Test {
 protected:
  static constexpr const char* kToken = "3f9c2a7d1e6b4c08a5d2e9f17b3c6a40";
  static server::AppConfig with_token() {
    auto config = TestServer::default_config();
    config.access.token = kToken;
    return config;
  }
  TestServer server_{with_token()};
  httplib::Client cli_ = plain_client();

  httplib::Client plain_client() {
    httplib::Client cli("127.0.0.1", server_.port());
    cli.set_read_timeout(30);
    return cli;
  }
};

TEST_F(TokenTest, EveryRouteButHealthNeedsTheToken) {
  const auto res = cli_.Get("/api/scenarios");
  expect_error(res, 401, "unauthorized", "Authorization");
  EXPECT_EQ(res->get_header_value("WWW-Authenticate"), "Bearer");
  expect_error(cli_.Get("/"), 401, "unauthorized", "Authorization");
  expect_error(cli_.Post("/api/sessions", "{}", "application/json"), 401, "unauthorized", "Authorization");
  EXPECT_EQ(server_.app().sessions().size(), 0u);
  const auto health = cli_.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST_F(TokenTest, TheBearerHeaderMustCarryTheWholeToken) {
  const std::string token = kToken;
  for (const std::string& wrong : Strings{token.substr(0, 31), token + "0", std::string(32, '0'), std::string()})
    expect_error(cli_.Get("/api/scenarios", {{"Authorization", "Bearer " + wrong}}), 401, "unauthorized", "Authorization");
  const auto res = cli_.Get("/api/scenarios", {{"Authorization", "bearer " + token}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

// The browser's way: open /?token=T once, then the cookie goes with every same-site request.
TEST_F(TokenTest, TheLinkSetsACookieAndTakesTheTokenOutOfTheAddress) {
  expect_error(cli_.Get("/?token=wrong"), 401, "unauthorized", "Authorization");
  const auto login = cli_.Get((std::string("/?token=") + kToken).c_str());
  ASSERT_TRUE(login);
  EXPECT_EQ(login->status, 303);
  EXPECT_EQ(login->get_header_value("Location"), "/");
  const std::string cookie = login->get_header_value("Set-Cookie");
  for (const char* part : {"quadlab_token=", "HttpOnly", "SameSite=Strict", "Path=/"})
    EXPECT_NE(cookie.find(part), std::string::npos) << cookie;
  const std::string pair = cookie.substr(0, cookie.find(';'));
  const httplib::Headers jar = {{"Cookie", "other=1; " + pair}};
  const auto page = cli_.Get("/", jar);
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  const auto created = cli_.Post("/api/sessions", jar, "{}", "application/json");
  ASSERT_TRUE(created);
  EXPECT_EQ(created->status, 201) << created->body;
  const auto alone = cli_.Get("/api/scenarios", {{"Cookie", pair}});  // the browser's usual header: one cookie
  ASSERT_TRUE(alone);
  EXPECT_EQ(alone->status, 200);
  expect_error(cli_.Get("/api/scenarios", {{"Cookie", "quadlab_token=nope"}}), 401, "unauthorized", "Authorization");
}

}  // namespace
}  // namespace quadlab::test
