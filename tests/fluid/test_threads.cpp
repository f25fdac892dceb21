// OpenMP threads inside a rank change the speed, not the numbers: the same multigrid cycles and
// physical steps give the same state in every bit on 1 and 2 threads (and 1 and 2 ranks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid_test_util.hpp"
#include "grid/threads.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

// Owned values of p, u, v, w after `cycles` steady FAS cycles and two BDF2 steps of the Re = 1000
// cavity (residual smoothing on) at `threads` threads. 33^3 with three levels: 33^3 and 17^3 above
// the threading threshold, 9^3 below it, so both paths run.
std::vector<double> cavity_state(int threads, int cycles) {
  const ScopedThreadCount count(threads);
  FluidParams p = vf::lid_cavity_params(1000.0);
  p.multigrid_levels = 3;
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 33, p, 1.5);
  c.solver->solve_steady(cycles, 0.0);
  c.solver->step(0.05);
  c.solver->step(0.05);
  std::vector<double> out;
  const FlowState& q = c.solver->state();
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    for (int comp = 0; comp < 4; ++comp) out.push_back(q[comp](i, j, k));
  });
  return out;
}

TEST(Threads, CavityCyclesAndStepsAreBitwiseTheSameOnOneAndTwoThreads) {
  ASSERT_GE(17LL * 17 * 17, kMinThreadedNodes);
  ASSERT_LT(9LL * 9 * 9, kMinThreadedNodes);
  const std::vector<double> one = cavity_state(1, 4);
  const std::vector<double> two = cavity_state(2, 4);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t n = 0; n < one.size(); ++n) differ += one[n] != two[n];
  EXPECT_EQ(differ, 0u) << "of " << one.size() << " values";
  double moved = 0.0;  // the comparison means something only if the flow has developed
  for (std::size_t n = 0; n < one.size(); n += 4) moved = std::max(moved, std::fabs(one[n + 1]));
  EXPECT_GT(moved, 0.1);
}

}  // namespace
}  // namespace hibmpm
