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
