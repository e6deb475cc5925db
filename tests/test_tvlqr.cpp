// TV-LQR: far from the end of a time-invariant problem it is the infinite-horizon LQR; on the
// circle it tracks with the study's accuracy.
#include <gtest/gtest.h>

#include "quadlab/lqr.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"
#include "quadlab/tvlqr.hpp"

namespace {

using namespace quadlab;

TEST(Tvlqr, ApproachesTheInfiniteHorizonGainFarFromTheEnd) {
  Spec spec = *scenario_spec("hover");
  spec.horizon = 3000;
  const Problem p = make_problem(spec, Vec6::Zero());
  const PlanarQuadrotor m(spec.model);
  const TvlqrSolution tv = tvlqr(m, p);
  ASSERT_TRUE(tv.ok);
  const LqrSolution lqr = hover_lqr(spec.model, spec.controller.Q, spec.controller.R);
  EXPECT_LT((tv.K[0] - lqr.K).cwiseAbs().maxCoeff(), 1e-6 * lqr.K.cwiseAbs().maxCoeff());
  EXPECT_LT(tv.k[0].norm(), 1e-9);  // hover is flyable: no affine term
  // Near the end the finite-horizon gain is visibly weaker.
  EXPECT_GT((tv.K[spec.horizon - 1] - lqr.K).cwiseAbs().maxCoeff(), 1e-2 * lqr.K.cwiseAbs().maxCoeff());
}

TEST(Tvlqr, CircleFromOnTheCircleTracksWithin3cmRms) {
  const RunResult r = run(*scenario_spec("circle"));
  EXPECT_LT(r.metrics.rms_position_error, 0.03);
  // The circle at θ = 0 is not exactly flyable, so the affine term carries real thrust.
  double k_max = 0.0;
  for (const Vec2& u : r.plan.policy.u_ref) k_max = std::max(k_max, (u - r.plan.problem.u_ref).cwiseAbs().maxCoeff());
  EXPECT_GT(k_max, 1e-3);
}

TEST(Tvlqr, WithoutTheAffineTermTheCircleIsTrackedWorse) {
  const Spec spec = *scenario_spec("circle");
  RunResult r = run(spec);
  Policy no_k = r.plan.policy;
  for (Vec2& u : no_k.u_ref) u = r.plan.problem.u_ref;
  const Trajectory tr = simulate(PlanarQuadrotor(spec.model), no_k, spec.initial_state, r.plan.problem.z_des, {});
  EXPECT_GT(evaluate(tr, r.plan.problem).rms_position_error, 2 * r.metrics.rms_position_error);
}

}  // namespace
