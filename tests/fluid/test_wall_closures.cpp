// Wall closures of the flow solver (docs/theory.md §4, §9): a closed box in
// a uniform body force must come to rest with the hydrostatic pressure
// p = f . x + c exactly (linear extrapolation of p at walls is exact for it,
// the compatibility correction lets the pressure level settle), on a
// stretched grid, with and without multigrid, on 1 and 2 ranks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

struct Hydrostatic {
  double vmax, spread;
};

Hydrostatic hydrostatic(int n, double stretch, int levels) {
  const Vec3 f(0.3, -1.0, 0.5);
  std::array<Stretching, 3> st{};
  if (stretch > 0)
    for (auto& a : st) a = Stretching{Stretching::Kind::both_ends, stretch, 0.5};
  const GridRecipe recipe = cartesian_grid({n, n, n}, Vec3(0, 0, 0), Vec3(1, 2, 1), {false, false, false}, st);
  FluidParams p = verification::lid_cavity_params(10.0);
  p.body_force = f;
  p.multigrid_levels = levels;
  p.tol_residual_abs = 1e-12;
  p.tol_divergence = 1e-12;
  verification::FlowCase c = test::make_flow_case(PETSC_COMM_WORLD, recipe, p,
                                                  BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip));
  test::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0, 0, 0, 0}; });
  const StepReport r = c.solver->solve_steady(20000, 0.0);
  EXPECT_TRUE(r.converged) << "residual " << r.residual << " div " << r.divergence;
  // p - f.x is uniform: compare every node with the centre node's value.
  const FlowState& q = c.solver->state();
  double pmin = 1e300, pmax = -1e300, vmax = 0.0;
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const double d = q.p(i, j, k) - f.dot(c.grid->x(i, j, k));
    pmin = std::min(pmin, d);
    pmax = std::max(pmax, d);
    vmax = std::max({vmax, std::fabs(q.u(i, j, k)), std::fabs(q.v(i, j, k)), std::fabs(q.w(i, j, k))});
  });
  const double spread = test::global_max(pmax) + test::global_max(-pmin);
  vmax = test::global_max(vmax);
  if (test::root())
    std::printf("[ hydrostatic ] %d^3, stretch %.1f, %d level(s): %d iterations, max |v| %.2e, spread of p - f.x "
                "%.2e\n",
                n, stretch, c.solver->multigrid_levels(), r.pseudo_iterations, vmax, spread);
  return {vmax, spread};
}

TEST(FluidWallClosures, HydrostaticBoxIsAtRestOnAUniformGrid) {
  for (int levels : {1, 4}) {
    const Hydrostatic h = hydrostatic(17, 0.0, levels);
    EXPECT_LT(h.vmax, 1e-11);
    EXPECT_LT(h.spread, 1e-10);
  }
}

// On a stretched grid the face value of p is the mean of the two nodes, not
// the value at the dual face's centroid: a second-order error that drives a
// spurious current, which must vanish at second order.
TEST(FluidWallClosures, HydrostaticSpuriousCurrentIsSecondOrderOnAStretchedGrid) {
  const Hydrostatic coarse = hydrostatic(9, 1.3, 3), fine = hydrostatic(17, 1.3, 4);
  const double order = std::log2(coarse.vmax / fine.vmax);
  if (test::root()) std::printf("[ hydrostatic ] stretched: order of max |v| %.2f\n", order);
  EXPECT_GT(order, 1.8);
}

}  // namespace
}  // namespace hibmpm
