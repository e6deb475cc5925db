// Work a request may ask for: solves on request threads share one gate (one per core), and a
// schedule is short enough that a pass over the horizon stays cheap (issue 7, items 5 and 6).
#include "server_fixture.hpp"
#include "session_helpers.hpp"
#include "solve_gate.hpp"

namespace quadlab::test {
namespace {

// The first plan of a session is a solve like POST /api/runs: with every slot taken it is 429
// (before: six heavy creates all ran at once, past the cores).
TEST(WorkLimits, SessionCreateTakesASolveSlot) {
  auto config = TestServer::default_config();
  config.max_solves = 1;
  TestServer server(config);
  httplib::Client cli = server.client();
  {
    const server::SolveGate::Slot held(server.app().solves());
    ASSERT_TRUE(held.ok());
    const auto res = post_json(cli, "/api/sessions", {{"spec", {{"scenario", "hover"}}}});
    expect_error(res, 429, "too_many_requests", nullptr);
    EXPECT_EQ(res->get_header_value("Retry-After"), "1");
    expect_error(post_json(cli, "/api/runs", {{"horizon", 1}}), 429, "too_many_requests", nullptr);
  }
  EXPECT_TRUE(create_session(cli).is_object());  // the slot is back
  EXPECT_EQ(server.app().sessions().size(), 1u);
}

TEST_F(ServerTest, ScheduleIsAtMost100Segments) {
  json schedule = json::array();
  for (int i = 0; i < 101; ++i) schedule.push_back({{"from", i * 10}, {"to", i * 10 + 10}, {"Q", {1, 1, 1, 1, 1, 1}}, {"target", {0, 0, 0, 0, 0, 0}}});
  const json spec = {{"scenario", "flip"}, {"horizon", 2000}, {"controller", {{"schedule", schedule}}}};
  expect_error(post_json(cli_, "/api/runs", spec), 422, "invalid_field", "controller.schedule");
  expect_error(post_json(cli_, "/api/sessions", {{"spec", spec}}), 422, "invalid_field", "spec.controller.schedule");
  schedule.erase(schedule.begin());  // 100 segments
  const auto res = post_json(cli_, "/api/runs", {{"scenario", "hover"}, {"horizon", 1010},
                                                  {"reference", {{"type", "schedule"}}},
                                                  {"controller", {{"type", "tvlqr"}, {"schedule", schedule}}}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body.substr(0, 300);
}

// A live session steps speed/dt times per wall second: a dt it cannot fly in real time is refused
// (before: dt = 1e-9 took a whole core and its GET 8 s; dt = 5e-324 never left step 0).
TEST_F(ServerTest, LiveSessionsRefuseADtTheyCannotFlyInRealTime) {
  for (const double dt : {1e-9, 5e-324, 4e-5})
    expect_error(post_json(cli_, "/api/sessions", {{"spec", {{"model", {{"dt", dt}}}}}}), 422, "invalid_field",
                 "spec.model.dt");
  const json view = create_session(cli_, {{"model", {{"dt", 1e-4}}}});  // 10000 steps/s at speed 1
  ASSERT_TRUE(view.is_object());
  const std::string id = view["id"];
  expect_error(patch_json(cli_, id, {{"speed", 10}}), 422, "invalid_field", "spec.model.dt");
  expect_error(patch_json(cli_, id, {{"spec", {{"model", {{"dt", 1e-5}}}}}}), 422, "invalid_field", "spec.model.dt");
  EXPECT_EQ(get_view(cli_, id)["speed"], 1.0);  // nothing changed
  const auto ok = post_json(cli_, "/api/runs", {{"horizon", 10}, {"model", {{"dt", 1e-9}}}});  // a whole run may
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

}  // namespace
}  // namespace quadlab::test
