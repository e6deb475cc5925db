// `quadlab serve`'s side of issue 25: beyond loopback it asks for a token unless told not to, and
// prints the URL that carries it (as Jupyter does); its access options refuse what cannot work.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "cli_runner.hpp"
#include "server_fixture.hpp"
#include "serve_process.hpp"

namespace quadlab::test {
namespace {

struct Served {
  int port = 0;
  std::string token;  // from the printed URL; empty: none
};

Served parse_serving(const std::string& line) {
  std::smatch m;
  if (!std::regex_match(line, m, std::regex(R"(quadlab serving http://[^/]+:(\d+)/(\?token=([0-9A-Za-z._~-]+))?)"))) {
    ADD_FAILURE() << "not a serving line: " << line;
    return {};
  }
  return {std::stoi(m[1]), m[3]};
}

int status_of(int port, const std::string& path, const std::string& token = "") {
  httplib::Client cli("127.0.0.1", port);
  cli.set_read_timeout(10);
  if (!token.empty()) cli.set_bearer_token_auth(token.c_str());
  const auto res = cli.Get(path.c_str());
  return res ? res->status : -1;
}

TEST(ServeSecurity, BeyondLoopbackAFreshTokenIsRequiredAndPrinted) {
  ServeProcess serve("--host 0.0.0.0 --port 0 --web-root /nonexistent");
  const Served s = parse_serving(serve.first_line());
  ASSERT_GT(s.port, 0);
  EXPECT_TRUE(std::regex_match(s.token, std::regex("[0-9a-f]{32}"))) << s.token;
  EXPECT_EQ(status_of(s.port, "/api/scenarios"), 401);
  EXPECT_EQ(status_of(s.port, "/api/scenarios", s.token), 200);
  EXPECT_EQ(status_of(s.port, "/api/health"), 200);
  ServeProcess again("--host 0.0.0.0 --port 0 --web-root /nonexistent");
  EXPECT_NE(parse_serving(again.first_line()).token, s.token);
}

TEST(ServeSecurity, NoTokenOptsOutAndLoopbackNeedsNone) {
  for (const char* args : {"--host 0.0.0.0 --port 0 --no-token --web-root /nonexistent", "--port 0 --web-root /nonexistent"}) {
    ServeProcess serve(args);
    const Served s = parse_serving(serve.first_line());
    ASSERT_GT(s.port, 0) << args;
    EXPECT_EQ(s.token, "") << args;
    EXPECT_EQ(status_of(s.port, "/api/scenarios"), 200) << args;
  }
}

TEST(ServeSecurity, TheTokenComesFromTheOptionOrTheEnvironment) {
  ServeProcess given("--port 0 --web-root /nonexistent --token given-token_1");
  const Served a = parse_serving(given.first_line());
  EXPECT_EQ(a.token, "given-token_1");
  EXPECT_EQ(status_of(a.port, "/api/scenarios"), 401);
  EXPECT_EQ(status_of(a.port, "/api/scenarios", "given-token_1"), 200);
  ServeProcess from_env("--port 0 --web-root /nonexistent", {"QUADLAB_TOKEN=from.env~token"});
  const Served b = parse_serving(from_env.first_line());
  EXPECT_EQ(b.token, "from.env~token");
  EXPECT_EQ(status_of(b.port, "/api/scenarios", "from.env~token"), 200);
}

void expect_refused(const std::string& args, const std::string& option) {
  const CliResult r = run_quadlab("serve --port 0 " + args);
  EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
  EXPECT_EQ(r.out, "") << args;
}

TEST(ServeSecurity, AccessOptionsThatCannotWorkAreRefused) {
  expect_refused("--token 'a b'", "--token");        // not a cookie's value
  expect_refused("--token 'a;b=c'", "--token");
  expect_refused("--token abc --no-token", "--no-token");
  expect_refused("--allow-host 'two words'", "--allow-host");
  expect_refused("--allow-host name:99999", "--allow-host");
  expect_refused("--allow-host ::1", "--allow-host");  // IPv6 goes in brackets
}

}  // namespace
}  // namespace quadlab::test
