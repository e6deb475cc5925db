#include "flight_plan.hpp"

namespace quadlab::server {

std::shared_ptr<FlightPlan> plan_flight(std::shared_ptr<const Spec> spec, std::uint64_t revision,
                                        std::uint64_t spec_revision, const Vec6& z, int n,
                                        const IterationCallback& callback, std::span<const Vec2> warm_u) {
  auto fp = std::make_shared<FlightPlan>();
  fp->spec = spec;
  fp->revision = revision;
  fp->spec_revision = spec_revision;
  fp->hold = hold_law(*spec);
  if (n < spec->horizon) {
    fp->plan = make_plan(*spec, z, n, callback, warm_u);
  } else {
    // Past the horizon only the hold law flies; a re-solve there just re-tunes it.
    fp->plan.start_step = n;
    fp->plan.z = {z};
    fp->plan.lqr = fp->hold.lqr;
    fp->plan.solver.status = lqr_status(fp->hold.lqr);
    fp->plan.solver.iterations = fp->hold.lqr.iterations;
  }
  return fp;
}

std::shared_ptr<FlightPlan> realigned(const FlightPlan& fp, const Vec6& z, int n) {
  auto out = std::make_shared<FlightPlan>(fp);
  realign(*out, z, n);
  return out;
}

}  // namespace quadlab::server
