#pragma once
// A plan as a live session flies it: the library's Plan over steps start..N, then the hold law
// that keeps the final target after N (on_end = hold).
#include <cstdint>
#include <memory>
#include <span>

#include "quadlab/plan.hpp"
#include "quadlab/spec.hpp"

namespace quadlab::server {

struct FlightPlan {
  std::shared_ptr<const Spec> spec;  // what it was solved for; the sim steps this spec's model
  std::uint64_t revision = 0;        // session revision when the solve started
  std::uint64_t spec_revision = 0;   // the spec change it answers
  Plan plan;
  HoldLaw hold;
};

// Solves the plan from state z at step n (n ≥ N gives only the hold law). The callback sees
// every iLQR iteration and may cancel; warm_u (size N − n) warm-starts iLQR.
std::shared_ptr<FlightPlan> plan_flight(std::shared_ptr<const Spec> spec, std::uint64_t revision,
                                        std::uint64_t spec_revision, const Vec6& z, int n,
                                        const IterationCallback& callback = {}, std::span<const Vec2> warm_u = {});

// A plan that may be flown: every gain and control finite.
bool finite_policy(const Plan& plan);

// The law that flies step n (≥ the plan's start) and its stage: the plan's policy, the hold law
// past the horizon, or, past the end of a receding-horizon window whose successor is late, an LQR
// about the reference built in `scratch`.
const Policy& law_at(const FlightPlan& fp, int n, int& stage, Policy& scratch);

// The state `steps` steps after z at step n, flying fp push-free: where the vehicle will be when a
// re-solve started now takes effect.
Vec6 predict_state(const FlightPlan& fp, const Vec6& z, int n, int steps);

// Where fp meant the vehicle to be at step n: its planned trajectory, or the hold target past it.
Vec6 planned_state(const FlightPlan& fp, int n);

// A plan that arrived after its start step, re-aligned to the vehicle: it starts at step n from
// the state z, so it is never flown from a past state. A trajectory plan (iLQR, MPC) keeps its
// gains and is rolled out from z to give the nominal it feeds back around; a reference plan (LQR,
// TV-LQR) is trimmed and its prediction redone from z.
std::shared_ptr<FlightPlan> realign(const FlightPlan& fp, const Vec6& z, int n);

}  // namespace quadlab::server
