#pragma once
// A live session driven step by step: paused, then stepped by command, its frames read back
// through a stream cursor, as the HTTP layer would, but without it.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <vector>

#include "quadlab/scenarios.hpp"
#include "session.hpp"

namespace quadlab::test {

using server::Session;
using server::SessionAction;
using server::SessionClock;
using server::StreamBatch;
using server::StreamCursor;

// Sanitizer builds run solves several times slower; real-time tests fly fewer cases there.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kInstrumented = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
inline constexpr bool kInstrumented = true;
#else
inline constexpr bool kInstrumented = false;
#endif
#else
inline constexpr bool kInstrumented = false;
#endif

inline std::unique_ptr<Session> start_session(const Spec& spec, server::SessionSettings settings = {}) {
  auto initial = server::plan_flight(std::make_shared<const Spec>(spec), 0, 0, spec.initial_state, 0);
  return std::make_unique<Session>("s-test", spec, 1.0, std::move(initial), settings);
}

inline void send(Session& s, SessionAction action, server::Vec3 impulse = server::Vec3::Zero()) {
  ASSERT_EQ(s.command({action, impulse}), server::CommandStatus::applied);
}

// Everything the stream has due now (waits at most 1 s for something to arrive).
inline StreamBatch read_batch(const Session& s, StreamCursor& cursor) {
  StreamBatch batch;
  const auto now = SessionClock::now();
  s.wait_events(cursor, now, now + std::chrono::seconds(1), false, batch);
  return batch;
}

// Pauses the session and returns a cursor positioned after every step run so far.
inline StreamCursor pause_and_follow(Session& s) {
  send(s, SessionAction::pause);
  StreamCursor cursor = s.open_cursor(std::nullopt);
  read_batch(s, cursor);  // the plan and status a new stream gets first
  return cursor;
}

}  // namespace quadlab::test
