#pragma once
// The re-planner's receding-horizon state for a live `mpc` session: one MpcPlanner (one solver
// workspace, warm-started from its previous window) per spec, and the spec's hold law. Used only
// by the re-planner thread.
#include <cstdint>
#include <memory>
#include <optional>

#include "flight_plan.hpp"
#include "quadlab/mpc.hpp"

namespace quadlab::server {

class LiveMpc {
 public:
  // The window from state z at step n, as a plan to fly. A new spec or epoch (a reset, a loop)
  // starts a fresh planner, whose first solve is a full one.
  std::shared_ptr<FlightPlan> solve(std::shared_ptr<const Spec> spec, std::uint64_t epoch, std::uint64_t revision,
                                    std::uint64_t spec_revision, const Vec6& z, int n,
                                    const IterationCallback& callback);

 private:
  std::shared_ptr<const Spec> spec_;
  std::uint64_t epoch_ = 0;
  std::optional<MpcPlanner> planner_;
  HoldLaw hold_;
};

}  // namespace quadlab::server
