// "No allocation inside an iteration": count operator new between the first and the last
// iteration callback of a flip solve.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "quadlab/ilqr.hpp"
#include "quadlab/scenarios.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace quadlab;

TEST(IlqrAllocation, IterationsDoNotAllocate) {
  for (const bool limited : {false, true}) {
    Spec spec = *scenario_spec("flip");
    if (limited) {
      spec.controller.u_min = Vec2::Zero();
      spec.controller.u_max = Vec2::Constant(10.0);
    }
    const Problem p = make_problem(spec, spec.initial_state);
    const std::vector<Vec2> u0(p.horizon(), p.u_ref);
    IlqrSolver solver{PlanarQuadrotor(spec.model)};
    long at_first = -1, at_last = -1;
    int iterations = 0;
    const IterationCallback cb = [&](const IterationInfo& info) {
      if (info.iteration == 1) at_first = g_allocations.load();
      at_last = g_allocations.load();
      iterations = info.iteration;
      return true;
    };
    const Solution& sol = solver.solve(p, u0, cb);
    ASSERT_GT(iterations, 5);
    EXPECT_EQ(sol.status, SolveStatus::converged);
    EXPECT_EQ(at_last - at_first, 0) << (limited ? "limited" : "free");
  }
}

}  // namespace
