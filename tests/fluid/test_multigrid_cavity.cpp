// FAS multigrid on the steady lid-driven cavity: the converged solution
// equals the single-grid one, in a number of cycles that does not grow with
// the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

vf::CavityRun cavity(int n, int levels, double drop) {
  vf::CavitySetup s;
  s.n = n;
  s.params = vf::lid_cavity_params(100.0);
  s.params.multigrid_levels = levels;
  s.params.tol_residual_abs = 0.0;
  s.params.tol_divergence = 1e-9;
  s.max_iterations = 40000;
  s.relative_drop = drop;
  return vf::lid_cavity_run(PETSC_COMM_WORLD, s);
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

// FAS changes the path, not the answer: converged fields agree with the
// single grid to the convergence tolerance, in fewer iterations that do not
// grow with the grid.
TEST(MultigridCavity, SameSolutionAsSingleGridInGridIndependentIterations) {
  const vf::CavityRun single = cavity(17, 1, 1e-10);
  const vf::CavityRun multi = cavity(17, 3, 1e-10);
  const vf::CavityRun multi33 = cavity(33, 4, 1e-10);
  ASSERT_TRUE(single.run.report.converged);
  ASSERT_TRUE(multi.run.report.converged);
  ASSERT_TRUE(multi33.run.report.converged);
  const double du = max_diff(single.profiles.u, multi.profiles.u), dv = max_diff(single.profiles.v, multi.profiles.v);
  if (test::root())
    std::printf("[ multigrid ] 17^3 single grid %d iterations, 3 levels %d cycles, 33^3 4 levels %d cycles; "
                "centreline difference u %.2e v %.2e\n",
                single.run.report.pseudo_iterations, multi.run.report.pseudo_iterations,
                multi33.run.report.pseudo_iterations, du, dv);
  EXPECT_LT(du, 1e-8);
  EXPECT_LT(dv, 1e-8);
  EXPECT_LT(multi.run.report.pseudo_iterations, single.run.report.pseudo_iterations / 3);
  EXPECT_LT(multi33.run.report.pseudo_iterations, 1.5 * multi.run.report.pseudo_iterations);
}

}  // namespace
}  // namespace hibmpm
