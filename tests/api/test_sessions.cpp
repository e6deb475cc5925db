// Live sessions over plain HTTP: create/get/patch/delete, commands, validation, the session limit,
// reaping, and that a burst of PATCHes ends on the newest plan (docs/API.md, "Live sessions").
// The event stream has its own file, test_sessions_stream.cpp.
#include <gtest/gtest.h>

#include <iostream>

#include "session_helpers.hpp"
#include "sse_reader.hpp"

namespace quadlab::test {
namespace {

class SessionsTest : public ServerTest {};

TEST_F(SessionsTest, CreateGetPatchDelete) {
  const json created = create_session(cli_, {{"scenario", "hover"}});
  ASSERT_FALSE(created.is_null());
  const std::string id = created["id"];
  EXPECT_EQ(created["events_url"], session_path(id) + "/events");
  EXPECT_EQ(created["status"], "running");
  EXPECT_EQ(created["revision"], 0);
  EXPECT_EQ(created["speed"], 1.0);
  EXPECT_EQ(created["spec"]["scenario"], "hover");
  EXPECT_EQ(created["last_solve"]["status"], "converged");

  // The clock runs on the server: the step count grows without anyone asking.
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() > 10; }));
  EXPECT_EQ(body_json(cli_.Get("/api/health"))["sessions"], 1);

  auto res = patch_json(cli_, id, {{"speed", 2}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  json view = body_json(res);
  EXPECT_EQ(view["speed"], 2.0);
  EXPECT_EQ(view["revision"], 1);

  res = patch_json(cli_, id, {{"spec", {{"controller", {{"Q", {1, 1, 1, 1, 1, 1}}}}}}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  view = body_json(res);
  EXPECT_EQ(view["revision"], 2);
  EXPECT_EQ(view["spec"]["controller"]["Q"], json({1, 1, 1, 1, 1, 1}));
  // The merge keeps what the PATCH did not name.
  EXPECT_EQ(view["spec"]["controller"]["type"], "lqr");
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["plan_revision"] == 2; }));

  res = cli_.Delete(session_path(id).c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 204);
  expect_error(cli_.Get(session_path(id).c_str()), 404, "not_found", nullptr);
  expect_error(cli_.Delete(session_path(id).c_str()), 404, "not_found", nullptr);
  EXPECT_EQ(body_json(cli_.Get("/api/health"))["sessions"], 0);
}

TEST_F(SessionsTest, ValidationErrorsNameTheField) {
  expect_error(post_json(cli_, "/api/sessions", {{"spec", {{"controller", {{"R", {1, -1}}}}}}}), 422,
               "invalid_field", "spec.controller.R[1]");
  expect_error(post_json(cli_, "/api/sessions", {{"speed", 50}}), 422, "invalid_field", "speed");
  expect_error(post_json(cli_, "/api/sessions", {{"speed", "fast"}}), 422, "invalid_field", "speed");
  expect_error(post_json(cli_, "/api/sessions", {{"bogus", 1}}), 422, "invalid_field", "bogus");
  expect_error(post_json(cli_, "/api/sessions", {{"spec", {{"scenario", "nope"}}}}), 422, "invalid_field",
               "spec.scenario");
  expect_error(post_json(cli_, "/api/sessions", {{"spec", 3}}), 422, "invalid_field", "spec");

  const json created = create_session(cli_);
  ASSERT_FALSE(created.is_null());
  const std::string id = created["id"];
  // A bad PATCH changes nothing: not the spec, not the speed, not the revision.
  expect_error(patch_json(cli_, id, {{"speed", 3}, {"spec", {{"controller", {{"R", {1, "x"}}}}}}}), 422,
               "invalid_field", "spec.controller.R[1]");
  expect_error(patch_json(cli_, id, {{"speed", 0.01}}), 422, "invalid_field", "speed");
  expect_error(patch_json(cli_, id, {{"spec", {{"horizon", -5}}}}), 422, "invalid_field", "spec.horizon");
  const json view = get_view(cli_, id);
  EXPECT_EQ(view["revision"], 0);
  EXPECT_EQ(view["speed"], 1.0);
  EXPECT_EQ(view["spec"]["controller"]["R"], json({1.0, 1.0}));

  expect_error(command(cli_, id, {{"action", "fly"}}), 422, "invalid_field", "action");
  expect_error(command(cli_, id, json::object()), 422, "invalid_field", "action");
  expect_error(command(cli_, id, {{"action", "push"}}), 422, "invalid_field", "impulse");
  expect_error(command(cli_, id, {{"action", "push"}, {"impulse", {1, 2}}}), 422, "invalid_field", "impulse");
  expect_error(command(cli_, id, {{"action", "push"}, {"impulse", {1, "a", 0}}}), 422, "invalid_field", "impulse[1]");
  expect_error(command(cli_, id, {{"action", "pause"}, {"impulse", {1, 0, 0}}}), 422, "invalid_field", "impulse");

  expect_error(cli_.Get("/api/sessions/nope"), 404, "not_found", nullptr);
  expect_error(patch_json(cli_, "nope", {{"speed", 2}}), 404, "not_found", nullptr);
  expect_error(command(cli_, "nope", {{"action", "pause"}}), 404, "not_found", nullptr);
  expect_error(cli_.Get("/api/sessions/nope/events"), 404, "not_found", nullptr);
}

TEST_F(SessionsTest, PauseStepResumeReset) {
  const json created = create_session(cli_);
  ASSERT_FALSE(created.is_null());
  const std::string id = created["id"];
  json view = body_json(command(cli_, id, {{"action", "pause"}}));
  EXPECT_EQ(view["status"], "paused");
  const int paused_at = view["step"];
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(get_view(cli_, id)["step"], paused_at);  // paused: the clock stands still

  view = body_json(command(cli_, id, {{"action", "step"}}));
  EXPECT_EQ(view["step"], paused_at + 1);
  EXPECT_EQ(view["status"], "paused");

  view = body_json(command(cli_, id, {{"action", "reset"}}));
  EXPECT_EQ(view["step"], 0);
  EXPECT_EQ(view["t"], 0.0);
  EXPECT_EQ(view["status"], "paused");

  view = body_json(command(cli_, id, {{"action", "resume"}}));
  EXPECT_EQ(view["status"], "running");
  EXPECT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() > 5; }));
}

TEST_F(SessionsTest, HoldHoldsAndLoopRestarts) {
  // 20 steps at 10×: the horizon ends within 0.1 s.
  json view = create_session(cli_, {{"horizon", 20}}, 10.0);
  ASSERT_FALSE(view.is_null());
  const std::string hold = view["id"];
  EXPECT_TRUE(eventually([&] { return get_view(cli_, hold)["status"] == "holding"; }));
  // Still simulating (holding the final target), past the horizon.
  EXPECT_TRUE(eventually([&] { return get_view(cli_, hold)["step"].get<int>() > 40; }));

  // Looping: the stream shows step 19 followed by step 0 back at the initial state, more than
  // once, and the session never reports holding.
  view = create_session(cli_, {{"horizon", 20}, {"on_end", "loop"}, {"initial_state", {0.5, 0, -0.5, 0, 0, 0}}}, 10.0);
  ASSERT_FALSE(view.is_null());
  const std::string loop = view["id"];
  SseReader stream(server_, session_path(loop) + "/events");
  const auto wraps = [](const SseReader::Events& evs) {
    std::vector<json> at_zero;
    int last = -1;
    for (const SseEvent& e : of(evs, "frame")) {
      const json frame = e.json();
      for (const json& s : frame["steps"]) {
        const int n = s["n"];
        if (last == 19 && n == 0) at_zero.push_back(s);
        last = n;
      }
    }
    return at_zero;
  };
  ASSERT_TRUE(stream.wait_for([&](const SseReader::Events& evs) { return wraps(evs).size() >= 2; }, 10000ms));
  const SseReader::Events events = stream.events();
  for (const json& s : wraps(events)) {
    EXPECT_EQ(s["t"], 0.0);
    EXPECT_EQ(s["z"], json({0.5, 0, -0.5, 0, 0, 0}));
  }
  for (const SseEvent& e : of(events, "frame")) {
    const json frame = e.json();  // kept: a range-for over e.json()["steps"] would outlive the temporary
    for (const json& s : frame["steps"]) EXPECT_LT(s["n"].get<int>(), 20);
  }
  for (const SseEvent& e : of(events, "status")) EXPECT_NE(e.json()["status"], "holding");
}

TEST(SessionLimit, PastTheLimitIs503WithRetryAfter) {
  auto config = TestServer::default_config();
  config.sessions.max_sessions = 2;
  TestServer server(config);
  httplib::Client cli = server.client();
  ASSERT_FALSE(create_session(cli).is_null());
  const json second = create_session(cli);
  ASSERT_FALSE(second.is_null());
  const auto res = post_json(cli, "/api/sessions", {{"spec", json::object()}});
  expect_error(res, 503, "session_limit", nullptr);
  ASSERT_TRUE(res);
  EXPECT_TRUE(res->has_header("Retry-After"));
  EXPECT_GT(std::stoi(res->get_header_value("Retry-After")), 0);
  // A freed slot can be taken again.
  ASSERT_EQ(cli.Delete(session_path(second["id"]).c_str())->status, 204);
  EXPECT_FALSE(create_session(cli).is_null());
}

TEST(SessionReaper, IdleSessionsAreReapedWatchedOnesAreNot) {
  auto config = TestServer::default_config();
  config.sessions.idle_timeout = std::chrono::seconds(1);
  config.sessions.reap_interval = std::chrono::milliseconds(100);
  TestServer server(config);
  httplib::Client cli = server.client();
  const std::string idle = create_session(cli)["id"];
  const std::string watched = create_session(cli)["id"];
  SseReader stream(server, session_path(watched) + "/events");
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") > 0; }));

  // Polled through /api/health: a GET of the session itself would count as activity.
  const auto live = [&] { return body_json(cli.Get("/api/health"))["sessions"].get<int>(); };
  EXPECT_TRUE(eventually([&] { return live() == 1; }, 4000ms));
  // The watched one lives on while its stream is open, and is reaped once it closes.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(live(), 1);
  EXPECT_EQ(cli.Get(session_path(idle).c_str())->status, 404);
  stream.stop();
  EXPECT_TRUE(eventually([&] { return live() == 0; }, 4000ms));
  EXPECT_EQ(cli.Get(session_path(watched).c_str())->status, 404);
}

// How many of a burst's solves coalesce depends on the machine's speed; tests/load/load.py reports
// it. This holds whatever the timing.
TEST_F(SessionsTest, RapidPatchesEndOnTheNewestPlanWithEverySolveAccountedFor) {
  const json created = create_session(cli_, {{"scenario", "flip"}});
  ASSERT_FALSE(created.is_null());
  const std::string id = created["id"];
  // A slider drag: 20 PATCHes back to back, each a new R.
  for (int i = 1; i <= 20; ++i) {
    const auto res = patch_json(cli_, id, {{"spec", {{"controller", {{"R", {1.0 + 0.01 * i, 1.0}}}}}}});
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(body_json(res)["revision"], i);
  }
  // The newest revision gets its plan.
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["plan_revision"] == 20; }, 10000ms));
  ASSERT_TRUE(eventually([&] {
    const json s = get_view(cli_, id)["solves"];
    return s["started"] == s["completed"].get<int>() + s["superseded"].get<int>() + s["failed"].get<int>();
  }, 10000ms)) << get_view(cli_, id)["solves"];
  const json view = get_view(cli_, id);
  const json& solves = view["solves"];
  EXPECT_EQ(view["spec"]["controller"]["R"], json({1.2, 1.0}));
  std::cout << "20 PATCHes: solves " << solves.dump() << "\n";  // how many coalesced is a race: a figure
  // What the server counts, whatever the timing: no solve without a PATCH to answer, none lost,
  // none failed, and the one that answers the newest revision was installed.
  EXPECT_GE(solves["started"].get<int>(), 1) << solves;
  EXPECT_LE(solves["started"].get<int>(), 20) << solves;
  EXPECT_EQ(solves["failed"], 0) << solves;
  EXPECT_GE(solves["completed"].get<int>(), 1) << solves;
  EXPECT_EQ(view["last_solve"]["status"], "converged");
}

}  // namespace
}  // namespace quadlab::test
