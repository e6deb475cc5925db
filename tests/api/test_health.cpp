// GET /api/health and GET /api/scenarios[/{name}].
#include "quadlab/scenarios.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

TEST_F(ServerTest, HealthSaysOkWithVersionAndSessionCount) {
  const auto res = cli_.Get("/api/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  const auto j = body_json(res);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["version"].is_string());
  EXPECT_EQ(j["sessions"], 0);
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

TEST_F(ServerTest, ScenariosListsEveryScenarioWithItsSpec) {
  const auto res = cli_.Get("/api/scenarios");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const auto list = body_json(res)["scenarios"];
  ASSERT_EQ(list.size(), scenarios().size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i]["name"], scenarios()[i].name);
    EXPECT_EQ(list[i]["description"], scenarios()[i].description);
    EXPECT_EQ(list[i]["spec"]["scenario"], scenarios()[i].name);
  }
}

TEST_F(ServerTest, ScenarioByNameIsItsDefaultSpecAndRoundTrips) {
  for (const Scenario& s : scenarios()) {
    const auto res = cli_.Get("/api/scenarios/" + s.name);
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const nlohmann::json spec = body_json(res);
    EXPECT_EQ(spec["scenario"], s.name);
    EXPECT_EQ(spec["horizon"], s.spec.horizon);
    // Sending the default spec back changes nothing.
    const auto run = post_json(cli_, "/api/runs", spec);
    ASSERT_TRUE(run);
    ASSERT_EQ(run->status, 200) << s.name << ": " << run->body.substr(0, 200);
    EXPECT_EQ(body_json(run)["spec"], spec) << s.name;
  }
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

// httplib's default SO_REUSEPORT would let a second server share the port unnoticed.
TEST(Serve, ASecondServerCannotTakeTheSamePort) {
  TestServer first;
  server::App second(TestServer::default_config());
  EXPECT_FALSE(second.http().bind_to_port("127.0.0.1", first.port()));
}

}  // namespace
}  // namespace quadlab::test
