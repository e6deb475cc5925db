// The Euler Riccati step's AVX2 kernel against the scalar step it replaces on x86-64-v3 builds,
// stage after stage from the same V, on the converged flip's stages (free and boxed) and on random
// stages with defects, boxes and non-convex Quu: they agree to rounding (README "Performance").
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "quadlab/plan.hpp"
#include "quadlab/riccati.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

#if QUADLAB_RICCATI_AVX2
// Each step in a function of its own: inlined side by side, GCC shares products between the two
// (CSE), and a product with a second use is no longer contracted into an FMA in the scalar step.
[[gnu::noinline]] bool scalar_step(const EulerLqStage& s, Value& V, double mu, bool boxed, Mat26& K, Vec2& k,
                                   SweepResult& acc) {
  return detail::euler_step_scalar(s, V, mu, boxed, K, k, acc);
}
[[gnu::noinline]] bool avx2_step(const EulerLqStage& s, Value& V, double mu, bool boxed, Mat26& K, Vec2& k,
                                 SweepResult& acc) {
  return detail::avx2::euler_step(s, V, mu, boxed, K, k, acc);
}

// The largest difference of a and b relative to the largest entry of a (0 if both are 0).
template <class M>
double rel(const M& a, const M& b) {
  const double scale = a.cwiseAbs().maxCoeff();
  const double d = (a - b).cwiseAbs().maxCoeff();
  return d == 0.0 ? 0.0 : d / scale;
}

struct Worst {
  double Vxx = 0, Vx = 0, K = 0, k = 0, dV = 0;
};

// One step of each from the same V (the scalar step's result goes on); false if only one failed.
bool step_both(const EulerLqStage& s, Value& V, double mu, bool boxed, Vec2& k, Worst& w) {
  Value Va = V, Vb = V;
  Mat26 Ka = Mat26::Constant(7.0), Kb = Mat26::Constant(7.0);
  Vec2 ka = k, kb = k;
  SweepResult ra, rb;
  const bool oka = scalar_step(s, Va, mu, boxed, Ka, ka, ra);
  const bool okb = avx2_step(s, Vb, mu, boxed, Kb, kb, rb);
  if (oka != okb) return false;
  if (oka) {
    w.Vxx = std::max(w.Vxx, rel(Va.Vxx, Vb.Vxx));
    w.Vx = std::max(w.Vx, rel(Va.Vx, Vb.Vx));
    w.K = std::max(w.K, rel(Ka, Kb));
    // Near convergence k is Qu's small remainder (1e-8 at the flip's end): against K's scale.
    w.k = std::max(w.k, (ka - kb).cwiseAbs().maxCoeff() / std::max(ka.cwiseAbs().maxCoeff(), Ka.cwiseAbs().maxCoeff()));
    w.dV = std::max(w.dV, std::abs(ra.dV_linear - rb.dV_linear) / std::max(std::abs(ra.dV_linear), 1e-300));
    V = Va;
    k = ka;
  }
  return true;
}

void expect_rounding_level(const Worst& w) {
  std::printf("worst relative differences: Vxx %.2e Vx %.2e K %.2e k %.2e dV %.2e\n", w.Vxx, w.Vx, w.K, w.k, w.dV);
  EXPECT_LT(w.Vxx, 1e-14);
  EXPECT_LT(w.Vx, 1e-14);
  EXPECT_LT(w.K, 1e-14);
  EXPECT_LT(w.k, 1e-14);
  EXPECT_LT(w.dV, 1e-12);
}

TEST(RiccatiKernels, Avx2EulerStepAgreesWithTheScalarStepOnTheFlip) {
  Worst w;
  for (const bool limited : {false, true}) {
    Spec spec = *scenario_spec("flip");
    if (limited) {
      spec.controller.u_min = Vec2::Zero();
      spec.controller.u_max = Vec2::Constant(10.0);
    }
    const Plan plan = make_plan(spec, spec.initial_state);
    const Problem& p = plan.problem;
    const PlanarQuadrotor model(spec.model);
    for (const double mu : {0.0, 0.01, 3.7}) {
      Value V;
      V.Vxx = p.terminal_hessian();
      V.Vx = p.terminal_gradient(plan.z.back());
      for (int n = p.horizon() - 1; n >= 0; --n) {
        const Vec2& u = plan.u[n];
        EulerLqStage s{.AB = model.euler_jacobians(u, sincos_theta(plan.z[n])),
                       .q = p.q[n],
                       .lz = p.q[n].cwiseProduct(plan.z[n] - p.z_des[n]),
                       .R = p.r.asDiagonal(),
                       .lu = p.r.cwiseProduct(u - p.u_ref)};
        if (limited) {
          s.du_min = p.u_min - u;
          s.du_max = p.u_max - u;
        }
        Vec2 k = Vec2::Zero();
        ASSERT_TRUE(step_both(s, V, mu, limited, k, w)) << "stage " << n << " mu " << mu;
      }
    }
  }
  expect_rounding_level(w);
}

TEST(RiccatiKernels, Avx2EulerStepAgreesWithTheScalarStepOnRandomStages) {
  std::mt19937_64 rng(31);
  Worst w;
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int failed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Value V;
    Mat6 L = Mat6::NullaryExpr([&](Eigen::Index, Eigen::Index) { return g(rng); });
    V.Vxx = L * L.transpose();
    if (trial % 7 == 0) V.Vxx -= 3.0 * Mat6::Identity();  // indefinite: Quu may not be PD
    V.Vxx = (0.5 * (V.Vxx + V.Vxx.transpose())).eval();
    V.Vx = Vec6::NullaryExpr([&](Eigen::Index) { return g(rng); });
    EulerLqStage s;
    s.AB = {0.01, 0.1 * g(rng), 0.1 * g(rng), 0.01 * g(rng), 0.01 * g(rng), 0.01 * g(rng)};
    s.q = Vec6::NullaryExpr([&](Eigen::Index) { return std::abs(g(rng)); });
    s.lz = Vec6::NullaryExpr([&](Eigen::Index) { return g(rng); });
    s.R = Vec2(std::abs(g(rng)), std::abs(g(rng))).asDiagonal();
    s.lu = Vec2(g(rng), g(rng));
    if (trial % 3 == 0) {
      s.affine = true;
      s.c = Vec6::NullaryExpr([&](Eigen::Index) { return 0.1 * g(rng); });
    }
    const bool boxed = trial % 2 == 1;
    if (boxed) {
      s.du_min = Vec2(-std::abs(uni(rng)), -std::abs(uni(rng)));
      s.du_max = Vec2(std::abs(uni(rng)), std::abs(uni(rng)));
    }
    const double mu = trial % 5 == 0 ? 0.0 : std::abs(g(rng));
    Vec2 k = Vec2(uni(rng), uni(rng));
    if (!step_both(s, V, mu, boxed, k, w)) {
      ++failed;
      ADD_FAILURE() << "only one step failed on trial " << trial;
      if (failed > 5) return;
    }
  }
  expect_rounding_level(w);
}
#else
TEST(RiccatiKernels, TheScalarStepIsTheOnlyOneInThisBuild) { GTEST_SKIP() << "no AVX2 + FMA in this build"; }
#endif

}  // namespace
