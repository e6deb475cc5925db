// Live re-planning in real time: the old plan keeps flying while a re-solve runs, so the new plan
// must start where the vehicle will be when it takes effect, not where it was when asked.
#include "session_test_util.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <thread>

#include "quadlab/enum_names.hpp"

namespace quadlab::test {
namespace {

using server::EditStatus;
using server::SessionState;
using server::Tracking;

struct Flight {
  std::unique_ptr<Session> session;
  StreamCursor cursor;
  int edit_step = 0;
};

// Steps a paused session to `steps` by command, so every flight starts its edit at a known step.
void step_to(Session& s, int steps) {
  for (int i = 0; i < steps; ++i) send(s, SessionAction::step);
}

Spec with_thrust_box(const Spec& s, double lo, double hi) {
  Spec t = s;
  t.controller.u_min = Vec2::Constant(lo);
  t.controller.u_max = Vec2::Constant(hi);
  return t;
}

struct Streamed {
  std::vector<server::StepRecord> steps;
  std::vector<server::StatusSnapshot> status;
};

// Everything streamed until the session has run past `until` (or `timeout`).
Streamed stream_until(Session& s, StreamCursor& cursor, int until, std::chrono::seconds timeout) {
  Streamed all;
  const auto deadline = SessionClock::now() + timeout;
  while (SessionClock::now() < deadline) {
    StreamBatch b = read_batch(s, cursor);
    all.steps.insert(all.steps.end(), b.steps.begin(), b.steps.end());
    if (b.status) all.status.push_back(*b.status);
    if (!all.steps.empty() && all.steps.back().n >= until) break;
  }
  return all;
}

bool said_off_plan(const Streamed& s) {
  for (const auto& st : s.status)
    if (st.tracking != Tracking::on_plan) return true;
  return false;
}

// The defect: on the flip, thrust limits [0, 6] switched on at step 345 while flying
// gave a "converged" plan that the vehicle could not follow (it ended at (22, −319)).
TEST(SessionReplan, TheFlipSurvivesAThrustLimitEditAtEveryStepFrom300To400) {
  const Spec flip = *scenario_spec("flip");
  std::vector<Flight> flights;
  for (int s = 300; s <= 400; s += kInstrumented ? 25 : 5) {
    Flight f;
    f.session = start_session(flip);
    f.cursor = pause_and_follow(*f.session);
    send(*f.session, SessionAction::reset);
    step_to(*f.session, s);
    read_batch(*f.session, f.cursor);  // the steps up to the edit
    f.edit_step = s;
    flights.push_back(std::move(f));
  }
  // All edits at once: the re-solves compete for the cores, as they would on a busy server, and
  // the old plan flies on during each of them.
  for (Flight& f : flights) {
    ASSERT_EQ(f.session->edit([](const Spec& s) { return with_thrust_box(s, 0.0, 6.0); }, std::nullopt),
              EditStatus::applied);
    send(*f.session, SessionAction::resume);
  }
  int flown = 0;
  for (Flight& f : flights) {
    const Streamed got = stream_until(*f.session, f.cursor, flip.horizon + 20, std::chrono::seconds(30));
    ASSERT_FALSE(got.steps.empty());
    ASSERT_GE(got.steps.back().n, flip.horizon) << "edit at " << f.edit_step;
    double worst = 0.0;
    bool in_box = true;  // once the limited plan flies, every control is in [0, 6]
    for (const auto& r : got.steps) {
      worst = std::max({worst, std::abs(r.z[kX]), std::abs(r.z[kY])});
      if (r.n > f.edit_step + 100) in_box = in_box && r.u.minCoeff() >= -1e-9 && r.u.maxCoeff() <= 6.0 + 1e-9;
    }
    // Sanitizer builds solve many times slower than the flight runs (a limited re-solve took over
    // 1 s under ASan in CI): there only the honesty of the status is checked, not the flying.
    if (!kInstrumented) {
      EXPECT_TRUE(in_box) << "edit at " << f.edit_step;
    }
    const Vec6 end = got.steps.back().z;
    const double miss = std::hypot(end[kX] - 3.0, end[kY]);
    const bool good = worst <= 10.0 && miss <= 0.5;
    flown += good ? 1 : 0;
    // Where the edit made the landing impossible, the status must have said so while it happened.
    // (A limited plan that swings past 10 m on its way is followed, and on_plan says just that.)
    EXPECT_TRUE(miss <= 0.5 || said_off_plan(got)) << "edit at " << f.edit_step << ": max |x|, |y| = " << worst
                                                   << " m, ended " << miss << " m from (3, 0), and tracking said on_plan";
  }
  // Most edits fly: before delay-aware re-plans, 7 of these 21 ended 6–205 m away; without the
  // prediction 15 fly. Now 20 or 21 do on an idle machine (a busy one adds latency).
  if (!kInstrumented) {
    EXPECT_GE(flown, static_cast<int>(0.8 * static_cast<double>(flights.size())))
        << flown << " of " << flights.size() << " edits flew to (3, 0)";
  }
}

// LQR about hover cannot fly the flip's reference (it heads off to x ≈ −40 m); the status must
// say lost soon after the vehicle leaves the region the targets span, (0..3, 0..3) plus 2 m.
TEST(SessionReplan, LqrOnTheFlipIsReportedLostWithinOneSecondOfLeaving) {
  Spec spec = *scenario_spec("flip");
  spec.controller.type = ControllerType::lqr;
  auto session = start_session(spec);
  StreamCursor cursor = pause_and_follow(*session);
  send(*session, SessionAction::reset);
  step_to(*session, spec.horizon);
  const StreamBatch b = read_batch(*session, cursor);
  int left = -1;
  for (const auto& r : b.steps) {
    const bool outside = r.z[kX] < -2.0 || r.z[kX] > 5.0 || r.z[kY] < -2.0 || r.z[kY] > 5.0;
    if (outside) {
      left = r.n;
      break;
    }
  }
  ASSERT_GE(left, 0) << "LQR was expected to leave the flip's region";
  // Step one by one from a fresh start and watch the status.
  send(*session, SessionAction::reset);
  int lost_at = -1;
  for (int n = 0; n < spec.horizon && lost_at < 0; ++n) {
    send(*session, SessionAction::step);
    if (session->view().status.tracking == Tracking::lost) lost_at = n;
  }
  ASSERT_GE(lost_at, 0) << "never reported lost";
  EXPECT_LE(lost_at, left + 100) << "left at step " << left << ", reported lost at " << lost_at;
}

// Past the horizon the hold law flies: the state is holding, and a vehicle pushed off the hold
// target is off its plan until the hold law brings it back.
TEST(SessionReplan, PastTheHorizonTheSessionIsHoldingAndAPushTakesItOffPlan) {
  Spec spec = *scenario_spec("hover");
  spec.horizon = 20;
  auto session = start_session(spec);
  [[maybe_unused]] StreamCursor cursor = pause_and_follow(*session);  // paused, with a stream open
  send(*session, SessionAction::reset);
  step_to(*session, 25);
  EXPECT_EQ(session->view().status.state, SessionState::paused);
  send(*session, SessionAction::resume);
  EXPECT_EQ(session->view().status.state, SessionState::holding);
  EXPECT_EQ(session->view().status.tracking, Tracking::on_plan);
  send(*session, SessionAction::pause);
  send(*session, SessionAction::push, server::Vec3(3.0, 0.0, 0.0));
  for (int i = 0; i < 40; ++i) send(*session, SessionAction::step);  // 3 m/s carries it ≈ 0.5 m+ away
  const auto v = session->view();
  EXPECT_EQ(v.status.tracking, Tracking::off_plan) << "error " << v.status.tracking_error;
  EXPECT_GT(v.status.tracking_error, 0.5);
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

Spec mpc_spec(const char* scenario) {
  Spec spec = *scenario_spec(scenario);
  spec.controller.type = ControllerType::mpc;
  return spec;
}

// The receding window moves with the vehicle: every step a new window starts one step ahead of
// it, from the state predicted there, and a push bends the next one.
TEST(SessionMpc, EveryStepAWindowStartsAheadOfTheVehicleAndAPushBendsIt) {
  const Spec spec = mpc_spec("hover");
  ASSERT_EQ(spec.controller.mpc.replan_every, 1);
  auto session = start_session(spec);
  StreamCursor cursor = pause_and_follow(*session);
  send(*session, SessionAction::reset);
  read_batch(*session, cursor);
  // Each step waits for the next solve to finish, or 1 s when a late re-planner has folded two
  // steps into one window. (Counting from the reset would then wait out every deadline after.)
  const auto step_and_wait = [&] {
    const auto done = session->view().solves.completed;
    send(*session, SessionAction::step);
    const auto deadline = SessionClock::now() + std::chrono::seconds(1);
    while (session->view().solves.completed <= done && SessionClock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return read_batch(*session, cursor);
  };
  std::vector<int> starts;
  for (int i = 0; i < 20; ++i) {
    StreamBatch b = step_and_wait();
    if (b.plan) starts.push_back(b.plan->plan.start_step);
  }
  ASSERT_GE(starts.size(), 15u) << "MPC should re-plan at (nearly) every step";
  for (std::size_t i = 1; i < starts.size(); ++i) EXPECT_GT(starts[i], starts[i - 1]);
  const int n = session->view().status.step;
  EXPECT_GE(starts.back(), n - 1);  // never behind the vehicle by more than the step in progress

  // A push of 1 m/s in x: the next window starts from a state moving at ≈ 1 m/s.
  // Stepping on without waiting would let the feedback slow the vehicle for as many steps as a
  // slow (sanitized) build is late.
  send(*session, SessionAction::push, server::Vec3(1.0, 0.0, 0.0));
  std::shared_ptr<const server::FlightPlan> bent;
  for (int i = 0; i < 5 && !bent; ++i) {
    StreamBatch b = step_and_wait();
    if (b.plan && b.plan->plan.start_step > n + 1) bent = b.plan;
  }
  ASSERT_TRUE(bent) << "no window after the push";
  // (Unpushed, vx stays within centimetres per second of 0.)
  EXPECT_GT(bent->plan.z.front()[kVx], 0.5) << "the window did not start from the pushed state";
  // And it plans back: the window ends far nearer the origin than a coast at that speed would.
  const double window_s = static_cast<double>(bent->plan.u.size()) * spec.model.dt;
  const double coast = bent->plan.z.front()[kX] + bent->plan.z.front()[kVx] * window_s;
  EXPECT_LT(std::abs(bent->plan.z.back()[kX]), 0.25 * coast) << "coasting would reach x = " << coast;
}

// A reset after an edit re-solves from step 0 once; the re-plans after it go on from the vehicle,
// with the edited weights, each window reaching 1 s past it.
TEST(SessionMpc, AfterAResetTheWindowsMoveOnWithTheVehicle) {
  auto session = start_session(mpc_spec("hover"));
  StreamCursor cursor = pause_and_follow(*session);
  const auto heavier = [](const Spec& s) {
    Spec t = s;
    t.controller.Q[0] = 200.0;
    return t;
  };
  ASSERT_EQ(session->edit(heavier, std::nullopt), EditStatus::applied);
  send(*session, SessionAction::reset);  // the initial plan predates the edit: a solve from step 0
  std::shared_ptr<const server::FlightPlan> last;
  for (int i = 0; i < 40; ++i) {
    send(*session, SessionAction::step);
    const auto deadline = SessionClock::now() + std::chrono::milliseconds(500);
    do {
      StreamBatch b = read_batch(*session, cursor);
      if (b.plan) last = b.plan;
    } while ((!last || last->plan.start_step < session->view().status.step) && SessionClock::now() < deadline);
  }
  ASSERT_TRUE(last);
  const int n = session->view().status.step;
  EXPECT_GE(last->plan.start_step, n - 1);
  EXPECT_GE(last->plan.start_step + static_cast<int>(last->plan.u.size()), n + 90)
      << "the window should reach about 1 s past the vehicle";
  EXPECT_EQ(last->spec->controller.Q[0], 200.0);
}

// In real time at 100 steps/s a live MPC session re-plans about every step, and each window flies.
TEST(SessionMpc, InRealTimeTheWindowIsReSolvedAndFlownAboutEveryStep) {
  auto session = start_session(mpc_spec("circle"));
  StreamCursor cursor = session->open_cursor(std::nullopt);
  std::set<int> flown;  // start steps of the plans the stream announced as flying
  const auto before = session->view();
  const auto until = SessionClock::now() + std::chrono::seconds(1);
  while (SessionClock::now() < until) {
    StreamBatch b = read_batch(*session, cursor);
    if (b.plan) flown.insert(b.plan->plan.start_step);
  }
  const auto after = session->view();
  const auto steps = after.status.step - before.status.step;
  EXPECT_GE(steps, 50);
  EXPECT_GE(static_cast<double>(flown.size()), 0.8 * steps) << flown.size() << " windows flown in " << steps << " steps";
  EXPECT_EQ(after.status.tracking, Tracking::on_plan) << after.status.tracking_error;
}

}  // namespace
}  // namespace quadlab::test
