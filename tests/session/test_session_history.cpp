// What a late reader gets: a stream opened after steps have run starts at step 0 of the current
// run (a reset or loop starts a new one), a resume continues after its id, and the recording holds
// the run from step 0 under its bound. Stepped while paused, so every count is exact.
#include "session_test_util.hpp"

namespace quadlab::test {
namespace {

using server::RunRecording;
using server::StepRecord;

// Pauses, flies a step of the old run (so it is never empty) and resets: the new run starts at
// step 0 with nothing flown yet. Then takes `steps` steps.
void fresh_run(Session& s, int steps) {
  send(s, SessionAction::pause);
  send(s, SessionAction::step);
  send(s, SessionAction::reset);
  for (int i = 0; i < steps; ++i) send(s, SessionAction::step);
}

std::vector<StepRecord> read_all(const Session& s, StreamCursor& cursor) { return read_batch(s, cursor).steps; }

TEST(SessionHistory, ANewStreamStartsAtStepZeroOfTheCurrentRun) {
  auto session = start_session(*scenario_spec("hover"));
  fresh_run(*session, 7);
  StreamCursor late = session->open_cursor(std::nullopt);
  const StreamBatch batch = read_batch(*session, late);
  ASSERT_EQ(batch.steps.size(), 7u);
  EXPECT_EQ(batch.dropped, 0u);
  for (int n = 0; n < 7; ++n) EXPECT_EQ(batch.steps[n].n, n);
  const std::uint64_t first_seq = batch.steps.front().seq;
  EXPECT_GT(first_seq, 0u) << "steps flown before the reset belong to the old run";

  // Another run: a new stream sees only it; a resume after the old run's last id sees it too.
  fresh_run(*session, 3);
  StreamCursor next = session->open_cursor(std::nullopt);
  const std::vector<StepRecord> steps = read_all(*session, next);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps.front().n, 0);
  EXPECT_EQ(steps.front().seq, first_seq + 7 + 1);  // + the old run's extra step
  StreamCursor resumed = session->open_cursor(batch.steps[4].seq);
  const std::vector<StepRecord> rest = read_all(*session, resumed);
  ASSERT_EQ(rest.size(), 3u + 3u);  // n = 5, 6 and fresh_run's extra 7 of the old run, then 0..2
  EXPECT_EQ(rest[0].n, 5);
  EXPECT_EQ(rest[2].n, 7);
  EXPECT_EQ(rest[3].n, 0);
}

TEST(SessionHistory, ARunLongerThanTheRingIsReportedAsDroppedToANewStream) {
  server::SessionSettings settings;
  settings.frame_capacity = 8;
  auto session = start_session(*scenario_spec("hover"), settings);
  fresh_run(*session, 12);
  StreamCursor late = session->open_cursor(std::nullopt);
  const StreamBatch batch = read_batch(*session, late);
  ASSERT_EQ(batch.steps.size(), 8u);
  EXPECT_EQ(batch.steps.front().n, 4);
  EXPECT_EQ(batch.dropped, 4u);
}

TEST(SessionHistory, TheRecordingIsTheRunFromStepZeroAndStopsAtItsBound) {
  server::SessionSettings settings;
  settings.record_capacity = 10;
  auto session = start_session(*scenario_spec("hover"), settings);
  fresh_run(*session, 6);
  StreamCursor cursor = session->open_cursor(std::nullopt);
  const std::vector<StepRecord> streamed = read_all(*session, cursor);
  RunRecording r = session->recording();
  ASSERT_EQ(r.steps.size(), 6u);
  ASSERT_EQ(streamed.size(), 6u);
  EXPECT_FALSE(r.truncated());
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    EXPECT_EQ(r.steps[i].n, static_cast<int>(i));
    EXPECT_EQ(r.steps[i].seq, streamed[i].seq);
    EXPECT_EQ(r.steps[i].z, streamed[i].z);
    EXPECT_EQ(r.steps[i].u, streamed[i].u);
  }

  for (int i = 0; i < 9; ++i) send(*session, SessionAction::step);
  r = session->recording();
  EXPECT_EQ(r.steps.size(), 10u);  // the first ten steps are kept, the rest only counted
  EXPECT_EQ(r.steps.back().n, 9);
  EXPECT_EQ(r.total, 15u);
  EXPECT_TRUE(r.truncated());
  EXPECT_EQ(r.capacity, 10u);

  send(*session, SessionAction::reset);
  r = session->recording();
  EXPECT_TRUE(r.steps.empty());
  EXPECT_EQ(r.total, 0u);
}

}  // namespace
}  // namespace quadlab::test
