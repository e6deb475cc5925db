#pragma once
// The study's flip as an iLQR problem, with or without the thrust limits [0, 10], and its
// hover-thrust initial controls: the case the solver tests and the allocation test both solve.
#include <vector>

#include "quadlab/problem.hpp"
#include "quadlab/scenarios.hpp"

namespace quadlab::test {

struct FlipProblem {
  Spec spec;
  Problem problem;
  std::vector<Vec2> u0;
};

inline FlipProblem flip_problem(bool limited) {
  Spec spec = *scenario_spec("flip");
  if (limited) {
    spec.controller.u_min = Vec2::Zero();
    spec.controller.u_max = Vec2::Constant(10.0);
  }
  Problem p = make_problem(spec, spec.initial_state);
  std::vector<Vec2> u0(p.horizon(), p.u_ref);
  return {spec, std::move(p), std::move(u0)};
}

}  // namespace quadlab::test
