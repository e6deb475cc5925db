#pragma once
// A plan as a live session flies it: the library's Flight (flight.hpp: the plan, then the hold
// law after N), stamped with the session revisions it answers.
#include <cstdint>
#include <memory>
#include <span>

#include "quadlab/flight.hpp"

namespace quadlab::server {

struct FlightPlan : Flight {
  std::uint64_t revision = 0;       // session revision when the solve started
  std::uint64_t spec_revision = 0;  // the spec change it answers
};

// Solves the plan from state z at step n (n ≥ N gives only the hold law). The callback sees
// every iLQR iteration and may cancel; warm_u (size N − n) warm-starts iLQR.
std::shared_ptr<FlightPlan> plan_flight(std::shared_ptr<const Spec> spec, std::uint64_t revision,
                                        std::uint64_t spec_revision, const Vec6& z, int n,
                                        const IterationCallback& callback = {}, std::span<const Vec2> warm_u = {});

// A copy of fp re-aligned to the vehicle at state z and step n (realign, flight.hpp).
std::shared_ptr<FlightPlan> realigned(const FlightPlan& fp, const Vec6& z, int n);

}  // namespace quadlab::server
