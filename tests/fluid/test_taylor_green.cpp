// Decaying 2-D Taylor-Green vortex in a triply periodic box (one period in x
// and y, 4 nodes in z): exact solution of the incompressible equations,
//   u = sin x cos y F, v = -cos x sin y F, p = (cos 2x + cos 2y) F^2 / 4, F = exp(-2t/Re).
// Measures the spatial order (uniform and non-orthogonal grids) and the
// temporal order of BDF2 (NUMERICS §1.6.1).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

using test::kPi;

std::array<double, 4> tgv(const Vec3& x, double t, double re) {
  const double f = std::exp(-2.0 * t / re);
  return {0.25 * (std::cos(2 * x[0]) + std::cos(2 * x[1])) * f * f, std::sin(x[0]) * std::cos(x[1]) * f,
          -std::cos(x[0]) * std::sin(x[1]) * f, 0.0};
}

// n x n x 4 nodes over [0,2pi]^2 x [0, 8pi/n]; `skew` > 0 adds the smooth
// periodic non-orthogonal perturbation x += skew sin(X) sin(Y) (1, 0.5, 0).
GridRecipe tgv_grid(int n, double skew) {
  const double lz = 4.0 * 2.0 * kPi / n;
  GridRecipe r = cartesian_grid({n, n, 4}, Vec3(0, 0, 0), Vec3(2 * kPi, 2 * kPi, lz), {true, true, true});
  if (skew > 0.0) {
    auto base = r.map;
    r.map = [=](int i, int j, int k) {
      Vec3 x = base(i, j, k);
      const double s = skew * std::sin(x[0]) * std::sin(x[1]);
      x[0] += s;
      x[1] += 0.5 * s;
      return x;
    };
  }
  return r;
}

FluidParams tgv_params(double re, double beta) {
  FluidParams p;
  p.reynolds = re;
  p.beta = beta;
  p.eps4_continuity = 1.0 / 32.0;
  p.cfl = 2.5;
  p.vnn = 0.5;
  p.max_pseudo_iterations = 5000;
  p.tol_residual_rel = 0.0;
  p.tol_residual_abs = 1e-10;
  p.tol_divergence = 1e-9;
  p.tol_update = 1e-10;
  return p;
}

struct TgvRun {
  double error_u = 0.0;  // max |u - u_exact| over u, v at t_end
  int pseudo = 0;
  std::unique_ptr<std::vector<double>> u;  // gathered u (rank 0)
};

// exact_start: levels n and n-1 are the exact solution at t = 0 and -dt, so
// the first step is already BDF2 and the temporal error stays far below the
// spatial one (the BDF1 start alone would leave a ~5e-5 error floor).
TgvRun run_tgv(int n, double skew, double re, double dt, int steps, double beta, bool exact_start) {
  const GridRecipe recipe = tgv_grid(n, skew);
  auto c = test::make_case(PETSC_COMM_WORLD, recipe, tgv_params(re, beta),
                           BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::periodic));
  if (exact_start) {
    FlowState qm(*c.grid, "m_");
    for_each(c.grid->owned(), [&](int i, int j, int k) {
      const auto v = tgv(c.grid->x(i, j, k), -dt, re);
      for (int comp = 0; comp < 4; ++comp) qm[comp](i, j, k) = v[comp];
    });
    test::set_initial(c, [&](const Vec3& x) { return tgv(x, 0.0, re); });
    c.solver->restore(c.solver->state(), c.solver->state(), qm, {dt, true}, 0.0, 0);
  } else {
    test::set_initial(c, [&](const Vec3& x) { return tgv(x, 0.0, re); });
  }
  TgvRun out;
  for (int s = 0; s < steps; ++s) {
    const StepReport r = c.solver->step(dt);
    EXPECT_TRUE(r.converged) << "n=" << n << " step " << s << " residual " << r.residual << " div " << r.divergence;
    out.pseudo += r.pseudo_iterations;
  }
  const double t = c.solver->time();
  out.error_u = test::max_error(c, [&](const Vec3& x) { return tgv(x, t, re); }, {1, 2});
  out.u = std::make_unique<std::vector<double>>(test::gather_natural(c.solver->state().u));
  return out;
}

void spatial_order(double skew, const char* label) {
  // beta ~ (a0 / 2)^2 with a0 = 1.5/dt critically damps the longest pseudo-acoustic mode (k = 1).
  const double re = 10.0, dt = 0.05, beta = 100.0;
  const int steps = 4;
  double e[3];
  const int ns[3] = {16, 32, 64};
  for (int g = 0; g < 3; ++g) {
    const auto t0 = std::chrono::steady_clock::now();
    const TgvRun r = run_tgv(ns[g], skew, re, dt, steps, beta, true);
    e[g] = r.error_u;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (test::root())
      std::printf("[ TGV %s ] n=%d  max|u-u_ex|=%.4e  pseudo iterations=%d (%d steps)  wall %.2fs\n", label, ns[g],
                  e[g], r.pseudo, steps, wall);
  }
  const double p1 = test::observed_order(e[0], e[1]), p2 = test::observed_order(e[1], e[2]);
  if (test::root()) std::printf("[ TGV %s ] observed orders %.3f %.3f\n", label, p1, p2);
  EXPECT_GE(p1, 1.8);
  EXPECT_GE(p2, 1.8);
}

TEST(FluidTaylorGreen, SpatialOrderUniformGrid) { spatial_order(0.0, "uniform"); }

TEST(FluidTaylorGreen, SpatialOrderNonOrthogonalGrid) { spatial_order(0.25, "skewed"); }

// Three time steps on one grid: the order from differences of successive
// solutions, (u_dt - u_dt/2) / (u_dt/2 - u_dt/4) = 2^p.
TEST(FluidTaylorGreen, TemporalOrderBdf2) {
  const double re = 2.0, t_end = 0.8;
  const int n = 24;
  const double dts[3] = {0.2, 0.1, 0.05};
  std::vector<double> u[3];
  for (int s = 0; s < 3; ++s) {
    const TgvRun r = run_tgv(n, 0.0, re, dts[s], int(std::lround(t_end / dts[s])), 50.0, false);
    u[s] = *r.u;
    if (test::root()) std::printf("[ TGV time ] dt=%.3f  max|u-u_ex|=%.4e  pseudo=%d\n", dts[s], r.error_u, r.pseudo);
  }
  if (test::root()) {
    double d01 = 0.0, d12 = 0.0;
    for (std::size_t i = 0; i < u[0].size(); ++i) {
      d01 = std::max(d01, std::fabs(u[0][i] - u[1][i]));
      d12 = std::max(d12, std::fabs(u[1][i] - u[2][i]));
    }
    const double p = test::observed_order(d01, d12);
    std::printf("[ TGV time ] |u_dt - u_dt/2|=%.4e |u_dt/2 - u_dt/4|=%.4e  observed order %.3f\n", d01, d12, p);
    EXPECT_GE(p, 1.8);
  }
}

}  // namespace
}  // namespace hibmpm
