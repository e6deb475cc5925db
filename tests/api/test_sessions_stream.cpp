// The live-session event stream: completeness of the frames, plan and status events, a PATCH
// changing the gains, a push showing in the frames, disconnects, and Last-Event-ID resume.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "session_helpers.hpp"
#include "sse_reader.hpp"

namespace quadlab::test {
namespace {

class SessionStreamTest : public ServerTest {
 protected:
  std::string start(const json& spec = json::object(), double speed = 1.0) {
    const json view = create_session(cli_, spec, speed);
    if (view.is_null()) return "nope";
    return view["id"];
  }
  std::string events_path(const std::string& id) const { return session_path(id) + "/events"; }
};

// All steps of the frames in `events`, in order.
// What the server counts, not what a client's clock sees (the frame rate and the realtime factor
// are figures of tests/load/load.py): every simulated step exactly once, in order, dt apart in
// simulated time, and the status event's own step and time agreeing with the frames.
TEST_F(SessionStreamTest, FramesCarryEveryStepOnceInOrder) {
  const std::string id = start();
  SseReader stream(server_, events_path(id));
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) {
    int steps = 0;
    for (const SseEvent& e : of(evs, "frame")) steps += static_cast<int>(e.json()["steps"].size());
    return steps >= 150 && count(evs, "status") >= 2;
  }, 15000ms));
  const SseReader::Events events = stream.events();
  stream.stop();

  // On connect: the current plan and a status, before any frame.
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events[0].event, "plan");
  EXPECT_EQ(events[1].event, "status");
  EXPECT_EQ(events[1].json()["status"], "running");

  // Every step exactly once, in order; ids are the last step of their frame; no frame is empty.
  const std::vector<json> all = steps_of(events);
  for (std::size_t i = 1; i < all.size(); ++i) ASSERT_EQ(all[i]["n"].get<int>(), all[i - 1]["n"].get<int>() + 1);
  for (const SseEvent& e : of(events, "frame")) {
    const json frame = e.json();
    ASSERT_FALSE(frame["steps"].empty());
    EXPECT_EQ(e.id, std::to_string(frame["steps"].back()["n"].get<int>()));
    EXPECT_EQ(frame["dropped"], 0);
  }
  // 100 steps per simulated second: t = n·dt, dt = 0.01 s.
  for (const json& s : all) ASSERT_NEAR(s["t"].get<double>(), 0.01 * s["n"].get<int>(), 1e-9) << s["n"];
  const json& s = all.back();
  EXPECT_EQ(s["z"].size(), 6u);
  EXPECT_EQ(s["u"].size(), 2u);
  EXPECT_EQ(s["z_des"].size(), 6u);

  // A status names the step the sim is at: never behind a frame already sent before it, and its
  // time is that step's. The realtime factor is reported as a number.
  int sent = -1;
  for (const SseEvent& e : events) {
    const json d = e.json();
    if (e.event == "frame") sent = d["steps"].back()["n"].get<int>();
    if (e.event != "status") continue;
    EXPECT_GE(d["step"].get<int>(), sent + 1) << e.data;
    EXPECT_NEAR(d["t"].get<double>(), 0.01 * d["step"].get<int>(), 1e-9) << e.data;
    EXPECT_TRUE(d["realtime_factor"].is_number()) << e.data;
    EXPECT_EQ(d["speed"], 1.0);
  }
}

TEST_F(SessionStreamTest, PatchOfQChangesTheGains) {
  const std::string id = start();
  SseReader stream(server_, events_path(id));
  // A few steps in, so the re-solve starts from a step of its own.
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") >= 3; }));
  const json before = of(stream.events(), "plan").front().json();
  EXPECT_EQ(before["revision"], 0);
  EXPECT_EQ(before["controller"], "lqr");
  EXPECT_EQ(before["gains"]["K"].size(), 2u);
  EXPECT_EQ(before["gains"]["K"][0].size(), 6u);
  EXPECT_LT(before["gains"]["spectral_radius"].get<double>(), 1.0);
  EXPECT_EQ(before["solver"]["status"], "converged");

  ASSERT_EQ(patch_json(cli_, id, {{"spec", {{"controller", {{"Q", {1000, 10, 1000, 10, 10, 1}}}}}}})->status, 200);
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) {
    for (const SseEvent& e : of(evs, "plan"))
      if (e.json()["revision"] == 1) return true;
    return false;
  }));
  const json after = of(stream.events(), "plan").back().json();
  EXPECT_EQ(after["revision"], 1);
  EXPECT_GT(after["start_step"].get<int>(), 0);  // re-solved from where the vehicle was
  double diff = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j)
      diff = std::max(diff, std::abs(after["gains"]["K"][i][j].get<double>() - before["gains"]["K"][i][j].get<double>()));
  EXPECT_GT(diff, 0.1) << "a 10× heavier position weight must stiffen the gains";
}

TEST_F(SessionStreamTest, IlqrRePlanStreamsSolverIterations) {
  const std::string id = start({{"scenario", "flip"}});
  SseReader stream(server_, events_path(id));
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "plan") >= 1; }));
  ASSERT_EQ(patch_json(cli_, id, {{"spec", {{"controller", {{"R", {2, 2}}}}}}})->status, 200);
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) {
    for (const SseEvent& e : of(evs, "plan"))
      if (e.json()["revision"] == 1) return true;
    return false;
  }, 10000ms));
  const auto solver = of(stream.events(), "solver");
  ASSERT_FALSE(solver.empty());
  EXPECT_EQ(solver.front().json()["revision"], 1);
  EXPECT_EQ(solver.front().json()["iteration"], 0);
  const json plan = of(stream.events(), "plan").back().json();
  EXPECT_EQ(plan["controller"], "ilqr");
  const int start_step = plan["start_step"];
  EXPECT_EQ(plan["z"].size(), static_cast<std::size_t>(1000 - start_step + 1));
  EXPECT_EQ(plan["u"].size(), static_cast<std::size_t>(1000 - start_step));
  EXPECT_TRUE(plan["gains"]["spectral_radius"].is_null());
}

TEST_F(SessionStreamTest, PushShowsInTheFollowingFrames) {
  const std::string id = start();
  SseReader stream(server_, events_path(id));
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") >= 5; }));
  ASSERT_EQ(command(cli_, id, {{"action", "push"}, {"impulse", {0.5, 2.0, -1.0}}})->status, 200);
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) {
    const auto steps = steps_of(evs);
    return !steps.empty() && steps.back()["z"][3].get<double>() > 0.5;  // vy is up
  }));
  // Between two consecutive steps the velocities jump by the impulse (plus a step of dynamics).
  const std::vector<json> steps = steps_of(stream.events());
  bool found = false;
  for (std::size_t i = 1; i < steps.size() && !found; ++i) {
    const json &a = steps[i - 1]["z"], &b = steps[i]["z"];
    if (b[3].get<double>() - a[3].get<double>() < 1.0) continue;
    found = true;
    EXPECT_NEAR(b[1].get<double>() - a[1].get<double>(), 0.5, 0.05);
    EXPECT_NEAR(b[3].get<double>() - a[3].get<double>(), 2.0, 0.05);
    EXPECT_NEAR(b[5].get<double>() - a[5].get<double>(), -1.0, 0.05);
  }
  EXPECT_TRUE(found);
}

TEST_F(SessionStreamTest, ClientDisconnectFreesItsStream) {
  const std::string id = start();
  {
    SseReader a(server_, events_path(id));
    SseReader b(server_, events_path(id));
    ASSERT_TRUE(a.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") > 0; }));
    ASSERT_TRUE(b.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") > 0; }));
    EXPECT_EQ(get_view(cli_, id)["streams"], 2);
    a.stop();
    EXPECT_TRUE(eventually([&] { return get_view(cli_, id)["streams"] == 1; }));
    // The other stream is unaffected.
    const int frames = count(b.events(), "frame");
    EXPECT_TRUE(b.wait_for([&](const SseReader::Events& evs) { return count(evs, "frame") > frames + 5; }));
  }
  EXPECT_TRUE(eventually([&] { return get_view(cli_, id)["streams"] == 0; }));
}

TEST_F(SessionStreamTest, DeleteEndsTheStream) {
  const std::string id = start();
  SseReader stream(server_, events_path(id));
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") > 0; }));
  ASSERT_FALSE(stream.ended());
  ASSERT_EQ(cli_.Delete(session_path(id).c_str())->status, 204);
  // The server ends the response by itself, with the chunked body's last chunk; the reader's own
  // read timeout (10 s) is longer than this wait, and heartbeats keep an open stream from timing out.
  EXPECT_TRUE(stream.wait_until_ended(5000ms));
  expect_error(cli_.Get(session_path(id).c_str()), 404, "not_found", nullptr);
}

TEST_F(SessionStreamTest, LastEventIdResumesWithoutDuplicates) {
  const std::string id = start();
  SseReader first(server_, events_path(id));
  ASSERT_TRUE(first.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") >= 10; }));
  first.stop();
  const SseReader::Events seen = first.events();
  const std::string last_id = of(seen, "frame").back().id;
  const int last_n = steps_of(seen).back()["n"];
  ASSERT_EQ(last_id, std::to_string(last_n));

  std::this_thread::sleep_for(200ms);  // steps go on while nobody listens
  SseReader second(server_, events_path(id), {{"Last-Event-ID", last_id}});
  ASSERT_TRUE(second.wait_for([](const SseReader::Events& evs) { return count(evs, "frame") >= 3; }));
  second.stop();
  const std::vector<json> resumed = steps_of(second.events());
  ASSERT_FALSE(resumed.empty());
  EXPECT_EQ(resumed.front()["n"].get<int>(), last_n + 1);  // nothing repeated, nothing lost
  EXPECT_EQ(of(second.events(), "frame").front().json()["dropped"], 0);
  std::set<int> ns;
  for (const json& s : resumed) EXPECT_TRUE(ns.insert(s["n"].get<int>()).second);
}

// A page that subscribes a while after POST (the first page always does, by a few frames) still
// gets every step of the run: the stream starts with the run's history from step 0, then goes live.
// After a reset the history is the new run's only.
TEST_F(SessionStreamTest, ALateStreamStartsAtStepZeroOfTheRun) {
  const std::string id = start();
  std::this_thread::sleep_for(300ms);  // ~30 steps nobody watched
  const auto contiguous_from_zero = [&](const char* when) {
    SseReader stream(server_, events_path(id));
    ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return steps_of(evs).size() >= 40; })) << when;
    const SseReader::Events events = stream.events();
    stream.stop();
    const std::vector<json> all = steps_of(events);
    EXPECT_EQ(all.front()["n"].get<int>(), 0) << when;
    for (std::size_t i = 1; i < all.size(); ++i)
      ASSERT_EQ(all[i]["n"].get<int>(), all[i - 1]["n"].get<int>() + 1) << when << " at " << i;
    EXPECT_EQ(of(events, "frame").front().json()["dropped"], 0) << when;
  };
  contiguous_from_zero("after the start");
  ASSERT_EQ(command(cli_, id, {{"action", "reset"}})->status, 200);
  std::this_thread::sleep_for(300ms);
  contiguous_from_zero("after a reset");
}

TEST_F(SessionStreamTest, StatusFollowsPauseAndResume) {
  const std::string id = start();
  SseReader stream(server_, events_path(id));
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return count(evs, "status") >= 1; }));
  ASSERT_EQ(command(cli_, id, {{"action", "pause"}})->status, 200);
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) {
    const auto st = of(evs, "status");
    return !st.empty() && st.back().json()["status"] == "paused";
  }));
  // Paused: status keeps coming (≥ 1/s) but frames stop.
  const int frames = count(stream.events(), "frame");
  const int statuses = count(stream.events(), "status");
  EXPECT_TRUE(stream.wait_for([&](const SseReader::Events& evs) { return count(evs, "status") >= statuses + 1; }, 2500ms));
  EXPECT_LE(count(stream.events(), "frame"), frames + 1);
  ASSERT_EQ(command(cli_, id, {{"action", "resume"}})->status, 200);
  EXPECT_TRUE(stream.wait_for([&](const SseReader::Events& evs) { return count(evs, "frame") > frames + 3; }));
}

}  // namespace
}  // namespace quadlab::test
