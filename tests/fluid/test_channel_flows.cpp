// Steady viscous flows with analytic solutions: plane Poiseuille flow driven
// by a body force, and circular Couette flow on the curvilinear annulus grid.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Channel y in [0,1] with 32 nodes across (31 cells), walls at y = 0 and 1,
// periodic x and z (4 nodes each), body force f_x: u = f Re y (1 - y) / 2.
TEST(FluidPoiseuille, BodyForceDrivenChannelMatchesParabola) {
  const int ny = 32;
  const double h = 1.0 / (ny - 1), re = 10.0, umax = 1.0;
  const GridRecipe recipe =
      cartesian_grid({4, ny, 4}, Vec3(0, 0, 0), Vec3(4 * h, 1.0, 4 * h), {true, false, true});
  FluidParams p;
  p.reynolds = re;
  p.beta = 1.0;
  p.body_force = Vec3(8.0 * umax / re, 0.0, 0.0);
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  p.tol_residual_abs = 1e-9;
  p.tol_divergence = 1e-9;
  auto c = test::make_case(PETSC_COMM_WORLD, recipe, p, BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip));
  test::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0, 0, 0, 0}; });
  const auto t0 = std::chrono::steady_clock::now();
  const StepReport r = c.solver->solve_steady(200000, 0.0);
  const double wall = seconds_since(t0);
  const double err = test::max_error(c, [&](const Vec3& x) {
    return std::array<double, 4>{0, 4.0 * umax * x[1] * (1.0 - x[1]), 0, 0};
  }, {1, 2, 3});
  if (test::root())
    std::printf("[ Poiseuille ] 4x32x4, Re=%g: %d pseudo iterations, residual %.2e -> %.2e, div %.2e, "
                "max|u-u_ex|/u_max = %.3e, wall %.2fs\n",
                re, r.pseudo_iterations, r.residual0, r.residual, r.divergence, err / umax, wall);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(err / umax, 1e-3);
}

// Inner cylinder r = 1 rotating with Omega = 1, outer r = 2 fixed, periodic
// axis: u_theta = A r + B / r, A = -Omega r1^2 / (r2^2 - r1^2), B = Omega r1^2 r2^2 / (r2^2 - r1^2).
struct CouetteResult {
  double error = 0.0;
  int iterations = 0;
  bool converged = false;
};

CouetteResult run_couette(int nr, int ntheta) {
  const double r1 = 1.0, r2 = 2.0, omega = 1.0, re = 10.0;
  const double hr = (r2 - r1) / (nr - 1);
  const GridRecipe recipe = annulus_grid({nr, ntheta, 4}, r1, r2, 0.0, 4 * hr, true);
  FluidParams p;
  p.reynolds = re;
  p.beta = 1.0;
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  p.tol_residual_abs = 1e-9;
  p.tol_divergence = 1e-8;
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip);
  b[Face::i_lo].kind = BoundaryKind::moving_wall;
  b[Face::i_lo].angular_velocity = Vec3(0, 0, omega);
  auto c = test::make_case(PETSC_COMM_WORLD, recipe, p, b);
  const double A = -omega * r1 * r1 / (r2 * r2 - r1 * r1), B = omega * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1);
  auto exact = [&](const Vec3& x) {
    const double r = std::hypot(x[0], x[1]), ut = A * r + B / r;
    // p = int u^2/r dr (up to a constant)
    const double pr = A * A * r * r / 2 + 2 * A * B * std::log(r) - B * B / (2 * r * r);
    return std::array<double, 4>{pr, -ut * x[1] / r, ut * x[0] / r, 0.0};
  };
  // Start from the analytic field: the pseudo iterations converge to the
  // discrete solution (to the absolute tolerance) whatever the start.
  test::set_initial(c, exact);
  const StepReport r = c.solver->solve_steady(400000, 0.0);
  CouetteResult out;
  out.error = test::max_error(c, exact, {1, 2, 3});
  out.iterations = r.pseudo_iterations;
  out.converged = r.converged;
  return out;
}

TEST(FluidCouette, AnnulusSecondOrder) {
  const int nr[3] = {9, 17, 33}, nt[3] = {24, 48, 96};
  double e[3];
  for (int g = 0; g < 3; ++g) {
    const auto t0 = std::chrono::steady_clock::now();
    const CouetteResult r = run_couette(nr[g], nt[g]);
    e[g] = r.error;
    if (test::root())
      std::printf("[ Couette ] %dx%dx4: max|v-v_ex| = %.4e, %d pseudo iterations, wall %.2fs\n", nr[g], nt[g], e[g],
                  r.iterations, seconds_since(t0));
    EXPECT_TRUE(r.converged);
  }
  const double p1 = test::observed_order(e[0], e[1]), p2 = test::observed_order(e[1], e[2]);
  if (test::root()) std::printf("[ Couette ] observed orders %.3f %.3f\n", p1, p2);
  EXPECT_GE(p1, 1.8);
  EXPECT_GE(p2, 1.8);
}

}  // namespace
}  // namespace hibmpm
