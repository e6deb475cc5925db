#pragma once
// The honest status of a live flight: is the vehicle where its plan says, off it, or lost?
// Thresholds with hysteresis, so a vehicle hovering at a threshold does not flicker.
#include <cmath>
#include <numbers>

#include "quadlab/types.hpp"
#include "session_types.hpp"

namespace quadlab::server {

// Position error from the flying plan past which the vehicle is off it (a push, a plan that cannot
// be flown from here), and past which (from the plan or the reference) it is lost.
inline constexpr double kOffPlanDistance = 0.5;  // m
inline constexpr double kLostDistance = 6.0;     // m: more than the study's largest target jump (4.2 m)
// Attitude this far from the reference is a tumble, not a manoeuvre.
inline constexpr double kLostAngle = 2.0 * std::numbers::pi;
// Leaving a worse state needs the error back under this fraction of its threshold.
inline constexpr double kHysteresis = 0.8;

inline double position_error(const Vec6& a, const Vec6& b) { return std::hypot(a[kX] - b[kX], a[kY] - b[kY]); }

// z: the vehicle at step n; planned: where the flying plan meant it to be; z_des: the reference.
inline Tracking classify_tracking(Tracking now, const Vec6& z, const Vec6& planned, const Vec6& z_des) {
  const double plan_error = position_error(z, planned);
  const double off_from_reference = position_error(z, z_des);
  const double lost_at = now == Tracking::lost ? kHysteresis * kLostDistance : kLostDistance;
  const double off_at = now != Tracking::on_plan ? kHysteresis * kOffPlanDistance : kOffPlanDistance;
  if (!in_state_range(z) || plan_error > lost_at || off_from_reference > lost_at ||
      std::abs(z[kTheta] - z_des[kTheta]) > kLostAngle)
    return Tracking::lost;
  return plan_error > off_at ? Tracking::off_plan : Tracking::on_plan;
}

}  // namespace quadlab::server
