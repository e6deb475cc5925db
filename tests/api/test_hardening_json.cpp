// Bodies and spec files no real client sends: 100k nested arrays in any typed field, a NUL byte,
// a spec "file" that is a directory or endless. Each used to crash (SIGSEGV, exit 139) or hang.

#include <cstdlib>
#include <fstream>

#include "json_parse.hpp"
#include "cli_runner.hpp"
#include "server_fixture.hpp"
#include "session_helpers.hpp"

namespace quadlab::test {
namespace {

// `prefix` + 100k '[' + 100k ']' + `suffix`: about 200 KB, well under the body limit.
std::string deep(const std::string& prefix, const std::string& suffix, char open = '[', char close = ']') {
  constexpr int kLevels = 100'000;
  return prefix + std::string(kLevels, open) + std::string(kLevels, close) + suffix;
}

std::string deep_objects(const std::string& prefix, const std::string& suffix) {
  std::string s = prefix;
  for (int i = 0; i < 100'000; ++i) s += "{\"a\":";
  s += "1";
  s += std::string(100'000, '}');
  return s + suffix;
}

void expect_too_deep(const httplib::Result& res, const char* field) {
  expect_error(res, 400, "too_deep", field);
}

TEST_F(ServerTest, DeeplyNestedValuesAre400NamingTheField) {
  const auto post = [&](const std::string& path, const std::string& body) {
    return cli_.Post(path.c_str(), body, "application/json");
  };
  expect_too_deep(post("/api/runs", deep(R"({"model":{"mass":)", "}}")), "model.mass");
  expect_too_deep(post("/api/runs", deep(R"({"scenario":)", "}")), "scenario");
  expect_too_deep(post("/api/runs", deep(R"({"controller":{"Q":[)", "]}}")), "controller.Q");
  expect_too_deep(post("/api/linearize", deep(R"({"z":)", "}")), "z");
  expect_too_deep(post("/api/runs", deep("", "")), nullptr);
  expect_too_deep(post("/api/sessions", deep_objects(R"({"spec":)", "}")), "spec.a.a.a");
  expect_too_deep(post("/api/sessions", deep(R"({"speed":)", "}")), "speed");

  const json view = create_session(cli_);
  ASSERT_TRUE(view.is_object());
  const std::string id = view["id"];
  expect_too_deep(post(session_path(id) + "/commands", deep(R"({"action":)", "}")), "action");
  expect_too_deep(cli_.Patch(session_path(id).c_str(), deep(R"({"spec":{"model":{"mass":)", "}}}"), "application/json"),
                  "spec.model.mass");
  EXPECT_EQ(cli_.Get("/api/health")->status, 200);
}

TEST_F(ServerTest, NestingUpToTheLimitIsStillReadAsJson) {
  // kMaxJsonDepth levels parse; the field reader then names the type error (422, not 400).
  const std::string body = R"({"model":{"mass":)" + std::string(server::kMaxJsonDepth - 2, '[') +
                           std::string(server::kMaxJsonDepth - 2, ']') + "}}";
  expect_error(cli_.Post("/api/runs", body, "application/json"), 422, "invalid_field", "model.mass");
}

TEST_F(ServerTest, NulByteIsNotTheEndOfTheBody) {
  const std::string body = std::string(R"({"horizon":3})") + '\0' + "garbage";
  expect_error(cli_.Post("/api/runs", body, "application/json"), 400, "bad_json", nullptr);
}

// A number that overflows a double is a 422 naming its field only when the rest of the body is
// JSON: nlohmann reports the overflow first, which made a syntax error after it a 422 too.
TEST_F(ServerTest, OverflowingNumberBeforeASyntaxErrorIsBadJson) {
  const auto post = [&](const std::string& body) { return cli_.Post("/api/runs", body, "application/json"); };
  expect_error(post(R"({"model":{"mass":1e999},})"), 400, "bad_json", nullptr);
  expect_error(post(R"({"model":{"mass":1e999} "horizon":3})"), 400, "bad_json", nullptr);
  expect_error(post(R"({"model":{"mass":-1e999e5}})"), 400, "bad_json", nullptr);
  expect_error(post(R"({"horizon":1e999, "model":)"), 400, "bad_json", nullptr);
  expect_error(post(R"({"horizon":1e999,"initial_state":)" + std::string(40, '[') + std::string(40, ']') + "}"), 400,
               "too_deep", "initial_state");
  // Still the field's 422 when the rest is JSON, naming the first overflowing number.
  expect_error(post(R"({"model":{"mass":1e999, "dt": 2e999}})"), 422, "invalid_field", "model.mass");
  expect_error(post(R"({"controller":{"Q":[1,2,3,4,5,1E+999]}})"), 422, "invalid_field", "controller.Q[5]");
}

TEST(ParseJson, OverflowIsTheFieldsFaultOnlyInOtherwiseValidJson) {
  const auto status_of = [](const std::string& text) {
    try {
      server::parse_json(text);
      return std::string("ok");
    } catch (const server::ApiError& e) {
      return std::to_string(e.status) + " " + std::string(name_of(e.code)) + " " + e.field;
    }
  };
  EXPECT_EQ(status_of("[1e999 x"), "400 bad_json ");
  EXPECT_EQ(status_of("[1e999, 2e999, 3 4]"), "400 bad_json ");
  EXPECT_EQ(status_of("\xEF\xBB\xBF[1, 1e999]"), "422 invalid_field [1]");  // after a byte order mark
  EXPECT_EQ(status_of("[1, 1e999]"), "422 invalid_field [1]");
  EXPECT_EQ(status_of("[1, 1e308]"), "ok");
  // The syntax error is reported where it is in the text as sent.
  try {
    server::parse_json(R"({"a": 1e999 ,, })");
    ADD_FAILURE() << "parsed";
  } catch (const server::ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("column 14"), std::string::npos) << e.what();
  }
}

// Messages quoting a value are C strings, so a \u0000 in a string cut them short: {"scenario":
// "fl\u0000ip"} said `unknown scenario "fl`. No field takes a NUL: a 422 naming the field.
TEST_F(ServerTest, NulCharacterInAStringIsNamedNotCut) {
  const auto post = [&](const std::string& path, const std::string& body) {
    return cli_.Post(path.c_str(), body, "application/json");
  };
  auto res = post("/api/runs", R"({"scenario":"fl\u0000ip"})");
  expect_error(res, 422, "invalid_field", "scenario");
  EXPECT_EQ(body_json(res)["error"]["message"], "must not contain a NUL character (\\u0000)") << res->body;

  res = post("/api/runs", R"({"model":{"ma\u0000ss":1}})");
  expect_error(res, 422, "invalid_field", "model");
  EXPECT_EQ(body_json(res)["error"]["message"], R"(has a key with a NUL character (\u0000): "ma\u0000ss")") << res->body;

  expect_error(post("/api/runs", R"({"controller":{"type":"ilqr","schedule":[{"from":0,"to":1,"Q":[1,1,1,1,1,1]},"\u0000"]}})"),
               422, "invalid_field", "controller.schedule[1]");
  expect_error(post("/api/sessions", R"({"spec":{"on_end":"lo\u0000op"}})"), 422, "invalid_field", "spec.on_end");
  const json view = create_session(cli_);
  ASSERT_TRUE(view.is_object());
  expect_error(post(session_path(view["id"]) + "/commands", R"({"action":"pu\u0000sh"})"), 422, "invalid_field", "action");
  EXPECT_EQ(cli_.Get("/api/health")->status, 200);
}

struct Exit {
  int code = -1;
  std::string err;  // the first line of standard error
};

Exit run_cli(const std::string& args) {
  const CliResult r = run_quadlab(args);
  return {r.exit_code, first_line(r.err)};
}

TEST(CliHardening, DeepSpecFileIsExit2NamingTheField) {
  const auto path = std::filesystem::temp_directory_path() / ("quadlab-deep-" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << deep(R"({"model":{"mass":)", "}}");
  const Exit e = run_cli("run hover --spec " + path.string());
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_EQ(e.err.rfind("error: model.mass: nests deeper than", 0), 0u) << e.err;
  std::filesystem::remove(path);
}

TEST(CliHardening, SpecFileErrorsAreWholeAndInOrder) {
  const auto path = std::filesystem::temp_directory_path() / ("quadlab-nul-" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << R"({"scenario":"fl\u0000ip"})";
  Exit e = run_cli("run hover --spec " + path.string());
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_EQ(e.err, R"(error: scenario: must not contain a NUL character (\u0000))");
  std::ofstream(path) << R"({"model":{"mass":1e999},})";
  e = run_cli("run hover --spec " + path.string());
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_EQ(e.err.rfind("error: --spec: [json.exception.parse_error.101]", 0), 0u) << e.err;
  std::filesystem::remove(path);
}

TEST(CliHardening, SpecFileIsBoundedAndMustBeAFile) {
  Exit e = run_cli("run hover --spec /dev/zero");
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_NE(e.err.find("--spec: /dev/zero is over 1048576 bytes"), std::string::npos) << e.err;
  e = run_cli("run hover --spec " + std::filesystem::temp_directory_path().string());
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_NE(e.err.find("is a directory"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace quadlab::test
