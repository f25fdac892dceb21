// Steady viscous flows with analytic solutions: plane Poiseuille flow driven
// by a body force, and circular Couette flow on the curvilinear annulus grid.
// The runs are verification::poiseuille_run and verification::couette_run,
// shared with the validation cases poiseuille and couette_polar.
#include <gtest/gtest.h>

#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

// Channel y in [0,1] with 32 nodes across (31 cells), walls at y = 0 and 1,
// periodic x and z (4 nodes each), body force f_x: u = f Re y (1 - y) / 2.
TEST(FluidPoiseuille, BodyForceDrivenChannelMatchesParabola) {
  const vf::PoiseuilleSetup s;  // 32 nodes, Re = 10, u_max = 1
  const vf::PoiseuilleRun r = vf::poiseuille_run(PETSC_COMM_WORLD, s);
  if (test::root())
    std::printf("[ Poiseuille ] 4x%dx4, Re=%g: %d pseudo iterations, residual %.2e -> %.2e, div %.2e, "
                "max|u-u_ex|/u_max = %.3e, wall %.2fs\n",
                s.ny, s.re, r.run.report.pseudo_iterations, r.run.report.residual0, r.run.report.residual,
                r.run.report.divergence, r.run.error.max / s.umax, r.run.wall_seconds);
  EXPECT_TRUE(r.run.report.converged);
  EXPECT_LE(r.run.error.max / s.umax, 1e-3);
}

// Inner cylinder r = 1 rotating with Omega = 1, outer r = 2 fixed, periodic axis.
TEST(FluidCouette, AnnulusSecondOrder) {
  const int nr[3] = {9, 17, 33}, nt[3] = {24, 48, 96};
  double e[3];
  for (int g = 0; g < 3; ++g) {
    vf::CouetteSetup s;
    s.nr = nr[g];
    s.ntheta = nt[g];
    const vf::SteadyRun r = vf::couette_run(PETSC_COMM_WORLD, s);
    e[g] = r.error.max;
    if (test::root())
      std::printf("[ Couette ] %dx%dx4: max|v-v_ex| = %.4e, L2 %.4e, %d pseudo iterations, wall %.2fs\n", nr[g], nt[g],
                  e[g], r.error.l2, r.report.pseudo_iterations, r.wall_seconds);
    EXPECT_TRUE(r.report.converged);
  }
  const double p1 = test::observed_order(e[0], e[1]), p2 = test::observed_order(e[1], e[2]);
  if (test::root()) std::printf("[ Couette ] observed orders %.3f %.3f\n", p1, p2);
  EXPECT_GE(p1, 1.8);
  EXPECT_GE(p2, 1.8);
}

}  // namespace
}  // namespace hibmpm
