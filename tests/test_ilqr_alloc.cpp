// "No allocation inside an iteration": count every operator new (plain and std::align_val_t,
// single and array) over a whole flip solve, iteration 0 included, once the workspace is reserved;
// and over a second solve on the same solver (a warm workspace, as a live session keeps one).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "quadlab/ilqr.hpp"
#include "quadlab/mpc.hpp"
#include "flip_problem.hpp"
#include "quadlab/scenarios.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted(std::size_t n, std::size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  n = n ? n : 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted(n, 0); }
void* operator new[](std::size_t n) { return counted(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return counted(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using namespace quadlab;

TEST(IlqrAllocation, ASolveWithAReservedWorkspaceDoesNotAllocate) {
  for (const bool limited : {false, true}) {
    const auto [spec, p, u0] = test::flip_problem(limited);
    IlqrSolver solver{PlanarQuadrotor(spec.model)};
    solver.reserve(p.horizon());
    int iterations = 0;
    const IterationCallback cb = [&](const IterationInfo& info) {
      iterations = info.iteration;
      return true;
    };
    for (const char* run : {"first solve", "second solve"}) {
      const long before = g_allocations.load();
      const Solution& sol = solver.solve(p, u0, cb);
      const long allocated = g_allocations.load() - before;
      ASSERT_GT(iterations, 5);
      EXPECT_EQ(sol.status, SolveStatus::converged);
      EXPECT_EQ(allocated, 0) << (limited ? "limited, " : "free, ") << run;
    }
  }
}

// MPC's steady state: once the planner has solved its largest window, re-solves (the window's
// problem, the DARE terminal from its cache, the warm start, the plan copies) allocate nothing.
TEST(IlqrAllocation, MpcReSolvesDoNotAllocate) {
  for (const char* name : {"circle", "flip"}) {
    Spec spec = *scenario_spec(name);
    spec.controller.type = ControllerType::mpc;
    spec.controller.u_min = Vec2::Zero();
    spec.controller.u_max = Vec2::Constant(10.0);
    MpcPlanner planner(spec);
    Vec6 z = planner.solve(spec.initial_state, 0).z[1];
    const long before = g_allocations.load();
    for (int n = 1; n < 300; ++n) {
      const Plan& plan = planner.solve(z, n);
      z = plan.z[1];
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
  }
}

// The counter itself counts: an aligned Eigen-sized allocation and a plain one both register.
TEST(IlqrAllocation, TheCounterSeesPlainAndAlignedNew) {
  struct alignas(64) Wide {
    double d[8];
  };
  const long before = g_allocations.load();
  // Through volatile pointers: a bare `delete new T` pair may be elided ([expr.new]), as clang
  // does at -O1.
  Mat6* volatile plain = new Mat6;
  delete plain;
  Wide* volatile wide = new Wide;  // over-aligned: operator new(std::size_t, std::align_val_t)
  delete wide;
  const std::vector<int> v(3);
  EXPECT_EQ(g_allocations.load() - before, 3);
}

}  // namespace
