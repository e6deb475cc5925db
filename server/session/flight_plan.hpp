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

}  // namespace quadlab::server
