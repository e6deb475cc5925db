// Bodies and spec files no real client sends: 100k nested arrays in any typed field, a NUL byte,
// a spec "file" that is a directory or endless. Each used to crash (SIGSEGV, exit 139) or hang.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "json_parse.hpp"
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

struct Exit {
  int code = -1;
  std::string err;
};

Exit run_cli(const std::string& args) {
  const std::string err_path = std::filesystem::temp_directory_path() / ("quadlab-hard-" + std::to_string(::getpid()));
  const int status = std::system((std::string(QUADLAB_CLI_PATH) + " " + args + " > /dev/null 2> " + err_path).c_str());
  Exit e;
  e.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  std::getline(in, e.err);
  return e;
}

TEST(CliHardening, DeepSpecFileIsExit2NamingTheField) {
  const auto path = std::filesystem::temp_directory_path() / ("quadlab-deep-" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << deep(R"({"model":{"mass":)", "}}");
  const Exit e = run_cli("run hover --spec " + path.string());
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_EQ(e.err.rfind("error: model.mass: nests deeper than", 0), 0u) << e.err;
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
