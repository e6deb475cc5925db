#include "live_mpc.hpp"

namespace quadlab::server {

std::shared_ptr<FlightPlan> LiveMpc::solve(std::shared_ptr<const Spec> spec, std::uint64_t epoch,
                                           std::uint64_t revision, std::uint64_t spec_revision, const Vec6& z,
                                           int n, const IterationCallback& callback) {
  if (spec != spec_) {
    spec_ = spec;
    planner_.emplace(*spec);
    hold_ = hold_law(*spec);
  } else if (epoch != epoch_) {
    planner_->reset();  // the previous window belongs to a flight that was restarted
  }
  epoch_ = epoch;
  if (n >= spec->horizon) return plan_flight(spec, revision, spec_revision, z, n);
  auto fp = std::make_shared<FlightPlan>();
  fp->spec = std::move(spec);
  fp->revision = revision;
  fp->spec_revision = spec_revision;
  fp->plan = planner_->solve(z, n, callback);
  fp->hold = hold_;
  return fp;
}

}  // namespace quadlab::server
