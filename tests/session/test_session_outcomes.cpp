// What a session answers, as result codes and snapshots: the cases the HTTP layer maps to 404,
// 422, 429 and 503, each worked by hand.
#include "session_test_util.hpp"

#include <set>
#include <stdexcept>
#include <thread>

#include "live_limits.hpp"
#include "session_manager.hpp"

namespace quadlab::test {
namespace {

using server::CommandStatus;
using server::EditStatus;
using server::NoteKind;

TEST(SessionOutcomes, ACommandPastTheQueueLimitIsRefusedAndOneOnAStoppedSessionFindsItClosed) {
  server::SessionSettings no_queue;
  no_queue.max_commands = 0;
  auto full = start_session(*scenario_spec("hover"), no_queue);
  EXPECT_EQ(full->command({SessionAction::pause, {}}), CommandStatus::queue_full);

  auto session = start_session(*scenario_spec("hover"));
  session->stop();
  EXPECT_EQ(session->command({SessionAction::pause, {}}), CommandStatus::closed);
  EXPECT_EQ(session->edit({}, 2.0), EditStatus::closed);
}

TEST(SessionOutcomes, AnEditTooFastToFlyLiveChangesNothing) {
  auto session = start_session(*scenario_spec("hover"));  // dt = 0.01: 100 steps/s at speed 1
  const auto before = session->view();
  // speed / dt = 10 / 0.01 = 1000 steps/s is fine; dt = 1e-5 at speed 1 is 100000 > 20000.
  EXPECT_EQ(session->edit({}, 10.0), EditStatus::applied);
  const auto fast = [](const Spec& s) {
    Spec t = s;
    t.model.dt = 1e-5;
    return t;
  };
  EXPECT_EQ(session->edit(fast, 1.0), EditStatus::too_fast);
  const auto after = session->view();
  EXPECT_EQ(after.status.revision, before.status.revision + 1);  // the speed edit only
  EXPECT_EQ(after.spec->model.dt, 0.01);
  EXPECT_EQ(after.status.speed, 10.0);
  EXPECT_TRUE(server::flyable_live(0.01, 10.0));
  EXPECT_FALSE(server::flyable_live(1e-5, 1.0));
}

TEST(SessionOutcomes, AMergeThatThrowsLeavesTheSessionAsItWas) {
  auto session = start_session(*scenario_spec("hover"));
  const auto before = session->view();
  const auto bad = [](const Spec&) -> Spec { throw std::invalid_argument("controller.R[1]: must be > 0"); };
  EXPECT_THROW(session->edit(bad, std::nullopt), std::invalid_argument);
  const auto after = session->view();
  EXPECT_EQ(after.status.revision, before.status.revision);
  EXPECT_EQ(after.spec, before.spec);
}

TEST(SessionOutcomes, AStreamOpenedAfterTheVehicleLeftTheSaneRangeStillLearnsWhy) {
  auto session = start_session(*scenario_spec("hover"));
  [[maybe_unused]] StreamCursor first = pause_and_follow(*session);  // paused, with a stream open from the start
  send(*session, SessionAction::push, server::Vec3(2 * kStateLimit, 0, 0));  // no codec here to refuse it
  send(*session, SessionAction::step);
  const auto view = session->view();
  EXPECT_EQ(view.status.state, server::SessionState::paused);

  StreamCursor late = session->open_cursor(std::nullopt);
  const StreamBatch batch = read_batch(*session, late);
  ASSERT_FALSE(batch.notes.empty());
  EXPECT_EQ(batch.notes.front().kind, NoteKind::error);
  EXPECT_NE(batch.notes.front().message.find("sane state range"), std::string::npos) << batch.notes.front().message;
  // A resume does not fly a diverged vehicle; a reset does.
  send(*session, SessionAction::resume);
  EXPECT_EQ(session->view().status.state, server::SessionState::paused);
  send(*session, SessionAction::reset);
  EXPECT_EQ(session->view().status.state, server::SessionState::running);
}

// Two clients editing at once each get the revision their own edit made: 1..2K, none twice.
TEST(SessionOutcomes, EachEditReportsItsOwnRevisionUnderConcurrentEdits) {
  auto session = start_session(*scenario_spec("hover"));
  constexpr int kEdits = 2000;
  std::vector<std::uint64_t> seen[2];
  const auto client = [&](int c) {
    for (int i = 0; i < kEdits; ++i) {
      server::SessionView after;
      ASSERT_EQ(session->edit({}, c == 0 ? 1.0 : 2.0, &after), EditStatus::applied);
      seen[c].push_back(after.status.revision);
    }
  };
  std::thread a(client, 0), b(client, 1);
  a.join();
  b.join();
  std::set<std::uint64_t> all(seen[0].begin(), seen[0].end());
  all.insert(seen[1].begin(), seen[1].end());
  EXPECT_EQ(all.size(), std::size_t(2 * kEdits));
  EXPECT_EQ(*all.begin(), 1u);
  EXPECT_EQ(*all.rbegin(), std::uint64_t(2 * kEdits));
}

TEST(SessionOutcomes, TheManagerRefusesPastItsLimitAndFreesTheSlotOnErase) {
  server::SessionConfig config;
  config.max_sessions = 1;
  server::SessionManager sessions(config);
  const auto a = sessions.create(*scenario_spec("hover"), 1.0);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(sessions.create(*scenario_spec("hover"), 1.0), nullptr);
  EXPECT_EQ(sessions.find(a->id()), a);
  EXPECT_TRUE(sessions.erase(a->id()));
  EXPECT_FALSE(sessions.erase(a->id()));
  EXPECT_NE(sessions.create(*scenario_spec("hover"), 1.0), nullptr);
}

}  // namespace
}  // namespace quadlab::test
