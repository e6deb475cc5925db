// The built `quadlab` binary: run, scenarios, the one-line errors, and agreement with the HTTP API.

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

// Runs `quadlab <args>` with `stdin_text` on standard input.
CliResult cli(const std::string& args, const std::string& stdin_text = "") { return run_quadlab(args, stdin_text); }

void expect_one_line_error(const CliResult& r, const std::string& field) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err.rfind("error: " + field + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, ValidationErrorsAreOneLineNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"model": {"mass": -0.6}})", "model.mass"},
      {R"({"controller": {"R": [1, 0]}})", "controller.R[1]"},
      {R"({"controller": {"R": [-1, 1]}})", "controller.R[0]"},
      {R"({"model": {"mass": "NaN"}})", "model.mass"},
      {R"({"model": {"inertia": 1e999}})", "model.inertia"},
      {R"({"horizon": 0})", "horizon"},
      {R"({"horizon": 100001})", "horizon"},
      {R"({"scenario": "nope"})", "scenario"},
      {R"({"model": {"colour": 1}})", "model.colour"},
      {R"({"controller": {"type": "pid"}})", "controller.type"},
      {R"({"controller": {"schedule": [{"from": 5, "to": 1, "Q": [1,1,1,1,1,1]}]}})", "controller.schedule[0].to"},
  };
  for (const auto& [spec, field] : cases) {
    SCOPED_TRACE(spec);
    expect_one_line_error(cli("run hover --spec -", spec), field);
  }
}

TEST(Cli, UnknownScenarioAndBadFlagsFail) {
  expect_one_line_error(cli("run loop_the_loop"), "scenario");
  expect_one_line_error(cli("run hover --format xml"), "--format");
  expect_one_line_error(cli("run hover --spec /nonexistent/spec.json"), "--spec");
  expect_one_line_error(cli("run hover --spec -", "{not json"), "--spec");
  EXPECT_NE(cli("run").exit_code, 0);
  EXPECT_NE(cli("fly hover").exit_code, 0);
  // serve checks its rows folder before it listens (a sweep would fail only later).
  expect_one_line_error(cli("serve --port 0 --sweep-dir /nonexistent/rows"), "--sweep-dir");
  expect_one_line_error(cli("serve --port 0 --sweep-dir " + std::string(QUADLAB_CLI_PATH)), "--sweep-dir");
}

// Option-parser errors read as the commands' own (issue 29): one line naming the option, exit 2,
// never CLI11's second line, and --seed's range as documented, [0, 2^64), not DBL_MAX in full.
TEST(Cli, ParserErrorsAreOneLineNamingTheOption) {
  const std::pair<const char*, const char*> cases[] = {
      {"run hover --seed -1", "--seed"},
      {"run hover --seed 18446744073709551616", "--seed"},
      {"run hover --seed 1.5", "--seed"},
      {"run hover --seed seven", "--seed"},
      {"run hover --colour red", "--colour"},
      {"run", "scenario"},
      {"", "command"},
      {"serve --port 70000", "--port"},
      {"serve --port http", "--port"},
      {"sweep --jobs many x.json", "--jobs"},
      {"compare", "file"},
  };
  for (const auto& [args, option] : cases) {
    SCOPED_TRACE(args);
    const CliResult r = cli(args);
    expect_one_line_error(r, option);
    EXPECT_LT(r.err.size(), 160u) << r.err;
  }
  EXPECT_EQ(cli("run hover --disturbance --seed 18446744073709551615 --spec -", R"({"horizon": 3})").exit_code, 0);
}

// A seed without pushes flies as asked, with a warning that it changes nothing.
TEST(Cli, SeedWithoutPushesWarnsOnStderr) {
  const std::string short_run = R"({"horizon": 3})";
  const CliResult alone = cli("run hover --seed 7 --spec -", short_run);
  EXPECT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(alone.err.rfind("warning: --seed: ", 0), 0u) << alone.err;
  EXPECT_EQ(std::count(alone.err.begin(), alone.err.end(), '\n'), 1) << alone.err;
  EXPECT_FALSE(json::parse(alone.out)["spec"]["disturbance"]["enabled"].get<bool>());
  EXPECT_EQ(cli("run hover --seed 7 --disturbance --spec -", short_run).err, "");
  EXPECT_EQ(cli("run hover --seed 7 --spec -", R"({"horizon": 3, "disturbance": {"enabled": true}})").err, "");
}

// The positional scenario is the one flown: a --spec naming another is refused, naming scenario.
TEST(Cli, SpecNamingAnotherScenarioIsRefused) {
  expect_one_line_error(cli("run hover --spec -", R"({"scenario": "flip"})"), "scenario");
  expect_one_line_error(cli("run hover --spec -", R"({"scenario": 3})"), "scenario");
  const CliResult same = cli("run circle --spec -", R"({"scenario": "circle", "horizon": 5})");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(json::parse(same.out)["spec"]["scenario"], "circle");
}

TEST(Cli, SpecFileMergesOverTheScenarioAndFlagsOverBoth) {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / ("quadlab-spec-" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << R"({"horizon": 40, "controller": {"R": [3, 3]}})";
  const CliResult r = cli("run hover --spec " + file.string() + " --disturbance --seed 42");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["spec"]["horizon"], 40);
  EXPECT_EQ(j["spec"]["controller"]["R"], json({3.0, 3.0}));
  EXPECT_EQ(j["spec"]["controller"]["Q"][0], 100.0);
  EXPECT_EQ(j["spec"]["disturbance"]["enabled"], true);
  EXPECT_EQ(j["spec"]["disturbance"]["seed"], 42);
  fs::remove(file);
}

TEST(Cli, CsvHasOneRowPerStep) {
  const CliResult r = cli("run circle --format csv --spec -", R"({"horizon": 25})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 26);
  EXPECT_EQ(r.out.rfind("t,x,vx,y,vy,theta,omega,u1,u2,", 0), 0u);
}

TEST(Cli, ScenariosPrintsWhatTheApiServes) {
  const CliResult r = cli("scenarios");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  TestServer server;
  httplib::Client client = server.client();
  const auto res = client.Get("/api/scenarios");
  ASSERT_TRUE(res);
  EXPECT_EQ(json::parse(r.out), json::parse(res->body));
}

// The same spec through the CLI and POST /api/runs gives the same trajectory.
TEST_F(ServerTest, FlipRunAgreesWithTheCli) {
  const CliResult r = cli("run flip");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json from_cli = json::parse(r.out);
  const json from_api = body_json(post_json(cli_, "/api/runs", {{"scenario", "flip"}}));
  ASSERT_EQ(from_cli["z"].size(), 1001u);
  ASSERT_EQ(from_api["z"].size(), 1001u);
  double worst = 0;
  for (std::size_t n = 0; n < 1001; ++n) {
    for (int i = 0; i < 6; ++i)
      worst = std::max(worst, std::abs(from_cli["z"][n][i].get<double>() - from_api["z"][n][i].get<double>()));
    if (n < 1000)
      for (int i = 0; i < 2; ++i)
        worst = std::max(worst, std::abs(from_cli["u"][n][i].get<double>() - from_api["u"][n][i].get<double>()));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(from_cli["spec"], from_api["spec"]);
  EXPECT_EQ(from_cli["solver"]["iterations"], from_api["solver"]["iterations"]);
}

}  // namespace
}  // namespace quadlab::test
