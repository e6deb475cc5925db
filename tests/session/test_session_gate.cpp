// A PATCH's background re-solve takes a slot of the solve gate (issue 7, item 6): with every slot
// held it waits and flies nothing; once a slot frees it solves and flies; superseded or stopped
// while waiting, it gives up.
#include "session_test_util.hpp"

#include <memory>
#include <optional>
#include <thread>

#include "solve_gate.hpp"

namespace quadlab::test {
namespace {

using server::EditStatus;
using server::SolveGate;

// Waits up to `limit` for pred() (the re-planner runs on its own thread).
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

server::SpecMerge with_q0(double q0) {
  return [q0](const Spec& s) {
    Spec next = s;
    next.controller.Q[0] = q0;
    return next;
  };
}

// A hover session on a gate of one slot, which the test holds from the start.
class SessionGate : public ::testing::Test {
 protected:
  SessionGate() : session(start_session(*scenario_spec("hover"), gated())), held(std::in_place, gate) {}

  server::SessionSettings gated() {
    server::SessionSettings settings;
    settings.gate = &gate;
    return settings;
  }

  SolveGate gate{1};
  std::unique_ptr<server::Session> session;
  std::optional<SolveGate::Slot> held;
};

TEST_F(SessionGate, APatchReSolveWaitsWhileEverySlotIsHeldAndFliesOnceOneFrees) {
  ASSERT_TRUE(held->ok());

  ASSERT_EQ(session->edit(with_q0(400.0), std::nullopt), EditStatus::applied);
  ASSERT_TRUE(eventually([&] { return session->view().solves.started == 1; }));
  // An LQR re-solve takes well under a millisecond: 300 ms without one completing is the wait.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(session->view().solves.completed, 0u) << "solved without a slot";
  EXPECT_EQ(session->view().plan_revision, 0u);
  EXPECT_EQ(gate.running(), 1);

  held.reset();
  ASSERT_TRUE(eventually([&] { return session->view().solves.completed == 1; }));
  // A plan made ahead of its step waits for it before it flies.
  EXPECT_TRUE(eventually([&] { return session->view().plan_revision == 1u; }));
  EXPECT_TRUE(eventually([&] { return gate.running() == 0; })) << "the re-solve gave its slot back";
}

TEST_F(SessionGate, AReSolveSupersededWhileWaitingGivesUpAndOnlyTheNewestFlies) {

  ASSERT_EQ(session->edit(with_q0(400.0), std::nullopt), EditStatus::applied);
  ASSERT_TRUE(eventually([&] { return session->view().solves.started == 1; }));
  ASSERT_EQ(session->edit(with_q0(30.0), std::nullopt), EditStatus::applied);
  ASSERT_TRUE(eventually([&] { return session->view().solves.superseded == 1; }))
      << "the waiting solve saw the newer request";
  ASSERT_TRUE(eventually([&] { return session->view().solves.started == 2; }));
  EXPECT_EQ(session->view().solves.completed, 0u);

  held.reset();
  ASSERT_TRUE(eventually([&] { return session->view().solves.completed == 1; }));
  EXPECT_TRUE(eventually([&] { return session->view().plan_revision == 2u; }));
  EXPECT_EQ(session->view().spec->controller.Q[0], 30.0);
  EXPECT_EQ(session->view().solves.completed, 1u) << "the superseded solve never ran";
}

TEST_F(SessionGate, ASessionStoppedWhileItsReSolveWaitsStopsWithoutTheSlot) {
  ASSERT_EQ(session->edit(with_q0(400.0), std::nullopt), EditStatus::applied);
  ASSERT_TRUE(eventually([&] { return session->view().solves.started == 1; }));
  session->stop();  // would hang here if the wait ignored stop
  EXPECT_EQ(session->view().solves.completed, 0u);
  EXPECT_EQ(gate.running(), 1) << "only the test's slot is held";
}

}  // namespace
}  // namespace quadlab::test
