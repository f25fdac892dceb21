// Decaying 2-D Taylor-Green vortex in a triply periodic box (one period in x
// and y, 4 nodes in z): exact solution of the incompressible equations.
// Measures the spatial order (uniform and non-orthogonal grids) and the
// temporal order of BDF2 (NUMERICS §1.6.1). The runs are
// verification::taylor_green_run, shared with the validation cases
// tgv_uniform and tgv_curvilinear.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

void spatial_order(double skew, const char* label) {
  // beta ~ (a0 / 2)^2 with a0 = 1.5/dt critically damps the longest pseudo-acoustic mode (k = 1).
  const double re = 10.0, dt = 0.05, beta = 100.0;
  const int steps = 4;
  const int ns[3] = {16, 32, 64};
  std::vector<double> h, emax, el2;
  for (int n : ns) {
    const vf::TaylorGreenRun r = vf::taylor_green_run(PETSC_COMM_WORLD, {n, skew, re, beta, dt, steps, true});
    EXPECT_TRUE(r.converged) << r.failure;
    h.push_back(2.0 * std::numbers::pi / n);
    emax.push_back(r.error.max);
    el2.push_back(r.error.l2);
    if (test::root())
      std::printf("[ TGV %s ] n=%d  max|u-u_ex|=%.4e  L2=%.4e  pseudo iterations=%d (%d steps)  wall %.2fs\n", label,
                  n, r.error.max, r.error.l2, r.pseudo_iterations, steps, r.wall_seconds);
  }
  const double p1 = test::observed_order(emax[0], emax[1]), p2 = test::observed_order(emax[1], emax[2]);
  const double fit = vf::fitted_order(h, el2);
  if (test::root()) std::printf("[ TGV %s ] observed orders (max norm) %.3f %.3f, fitted L2 order %.3f\n", label, p1, p2, fit);
  EXPECT_GE(p1, 1.8);
  EXPECT_GE(p2, 1.8);
  EXPECT_GE(fit, 1.8);
}

TEST(FluidTaylorGreen, SpatialOrderUniformGrid) { spatial_order(0.0, "uniform"); }

TEST(FluidTaylorGreen, SpatialOrderNonOrthogonalGrid) { spatial_order(0.25, "skewed"); }

// Three time steps on one grid: the order from differences of successive
// solutions, (u_dt - u_dt/2) / (u_dt/2 - u_dt/4) = 2^p.
TEST(FluidTaylorGreen, TemporalOrderBdf2) {
  const double re = 2.0, t_end = 0.8, beta = 50.0;
  const int n = 24;
  const double dts[3] = {0.2, 0.1, 0.05};
  std::vector<vf::TaylorGreenRun> runs;
  for (double dt : dts) {
    runs.push_back(vf::taylor_green_run(PETSC_COMM_WORLD, {n, 0.0, re, beta, dt, int(std::lround(t_end / dt)), false}));
    EXPECT_TRUE(runs.back().converged) << runs.back().failure;
    if (test::root())
      std::printf("[ TGV time ] dt=%.3f  max|u-u_ex|=%.4e  pseudo=%d\n", dt, runs.back().error.max,
                  runs.back().pseudo_iterations);
  }
  const vf::ErrorNorms d01 = vf::snapshot_difference(PETSC_COMM_WORLD, runs[0].snapshot, runs[1].snapshot);
  const vf::ErrorNorms d12 = vf::snapshot_difference(PETSC_COMM_WORLD, runs[1].snapshot, runs[2].snapshot);
  const double p = test::observed_order(d01.max, d12.max), p_l2 = test::observed_order(d01.l2, d12.l2);
  if (test::root())
    std::printf("[ TGV time ] |u_dt - u_dt/2|=%.4e |u_dt/2 - u_dt/4|=%.4e  observed order %.3f (L2 %.3f)\n", d01.max,
                d12.max, p, p_l2);
  EXPECT_GE(p, 1.8);
  EXPECT_GE(p_l2, 1.8);
}

}  // namespace
}  // namespace hibmpm
