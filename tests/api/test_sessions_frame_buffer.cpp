// The bounded ring behind every session stream: fixed memory, newest wins, and a lagging reader
// learns exactly how many steps it missed.
#include <gtest/gtest.h>

#include <vector>

#include "frame_buffer.hpp"

namespace quadlab::server {
namespace {

StepRecord step(int n) {
  StepRecord r;
  r.n = n;
  return r;
}

TEST(FrameBuffer, ReadsWhatIsNewInOrder) {
  BoundedRing<StepRecord> ring(8);
  EXPECT_EQ(ring.next_seq(), 0u);
  for (int n = 0; n < 5; ++n) ring.push(step(n));
  std::vector<StepRecord> out;
  EXPECT_EQ(ring.read_from(2, out), 0u);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].seq, 2u);
  EXPECT_EQ(out[0].n, 2);
  EXPECT_EQ(out[2].n, 4);
  out.clear();
  EXPECT_EQ(ring.read_from(ring.next_seq(), out), 0u);
  EXPECT_TRUE(out.empty());
}

TEST(FrameBuffer, ALaggingReaderGetsTheNewestAndTheDroppedCount) {
  BoundedRing<StepRecord> ring(8);
  for (int n = 0; n < 20; ++n) ring.push(step(n));
  EXPECT_EQ(ring.oldest_seq(), 12u);
  std::vector<StepRecord> out;
  EXPECT_EQ(ring.read_from(3, out), 9u);  // seqs 3..11 were overwritten
  ASSERT_EQ(out.size(), 8u);
  EXPECT_EQ(out.front().n, 12);
  EXPECT_EQ(out.back().n, 19);
}

TEST(FrameBuffer, SeqKeepsCountingWhenStepsStartAgain) {
  BoundedRing<StepRecord> ring(4);
  ring.push(step(0));
  ring.push(step(1));
  ring.push(step(0));  // a reset: n starts again, seq does not
  std::vector<StepRecord> out;
  ring.read_from(2, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 2u);
  EXPECT_EQ(out[0].n, 0);
}

}  // namespace
}  // namespace quadlab::server
