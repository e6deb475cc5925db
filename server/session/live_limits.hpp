#pragma once
// What a live session can fly: the bounds the codec validates against, the schema documents and
// the session itself checks, written once.
namespace quadlab::server {

// Simulated seconds per wall second.
inline constexpr double kMinSpeed = 0.1, kMaxSpeed = 10.0;
// A push beyond this per component (m/s, rad/s) is a typo, not a disturbance.
inline constexpr double kMaxImpulse = 100.0;
// A session flies speed / dt steps per wall second on its own thread; past this many it could not
// keep up (and dt = 5e-324 would never leave step 0).
inline constexpr double kMaxLiveStepsPerSecond = 20000;

inline bool flyable_live(double dt, double speed) { return speed / dt <= kMaxLiveStepsPerSecond; }

}  // namespace quadlab::server
