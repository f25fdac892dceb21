// OpenMP threads inside a rank change the speed, not the numbers: the same multigrid cycles and
// physical steps give the same state in every bit on 1 and 2 threads (and 1 and 2 ranks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid/flags.hpp"
#include "fluid/residual.hpp"
#include "fluid/state.hpp"
#include "fluid_test_util.hpp"
#include "grid/generators.hpp"
#include "grid/metrics.hpp"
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

// The per-region compatibility correction of two-sided bodies (region sums per plane, added in
// plane order): the same volumes and corrected residual in every bit on 1 and 2 threads.
std::vector<double> region_corrected_residual(int threads) {
  const ScopedThreadCount count(threads);
  const GridRecipe r = cartesian_grid({25, 23, 21}, Vec3(0, 0, 0), Vec3(1, 1, 1), {false, false, false});
  const Grid g(PETSC_COMM_WORLD, r.layout, r.map);
  const Metrics m(g);
  NodeFlags flags(g);
  test::mark_three_fluid_regions(flags);
  std::vector<double> out = fluid_volumes(m, flags);
  FlowState res(g, "res_");
  for_each(g.owned(), [&](int i, int j, int k) { res.p(i, j, k) = 1.0 + std::sin(i + 2.0 * j + 3.0 * k); });
  remove_mass_imbalance(m, flags, out, false, res);
  for_each(g.owned(), [&](int i, int j, int k) { out.push_back(res.p(i, j, k)); });
  return out;
}

TEST(Threads, RegionMassCorrectionIsBitwiseTheSameOnOneAndTwoThreads) {
  ASSERT_GE(25LL * 23 * 21 / mpi_size(PETSC_COMM_WORLD), kMinThreadedNodes);
  const std::vector<double> one = region_corrected_residual(1);
  const std::vector<double> two = region_corrected_residual(2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t n = 0; n < one.size(); ++n) differ += one[n] != two[n];
  EXPECT_EQ(differ, 0u) << "of " << one.size() << " values";
}

}  // namespace
}  // namespace hibmpm
