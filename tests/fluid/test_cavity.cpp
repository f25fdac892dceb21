// Lid-driven cubic cavity: steady convergence at Re = 100 (coarse grid), and
// 1 vs 2 ranks giving identical fields after a few physical steps.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

// Cavity [0,1]^3, lid y = 1 moving with u = 1, all other walls fixed.
test::FluidCase make_cavity(MPI_Comm comm, int n, const FluidParams& p) {
  const GridRecipe recipe = cartesian_grid({n, n, n}, Vec3(0, 0, 0), Vec3(1, 1, 1), {false, false, false});
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip);
  b[Face::j_hi].kind = BoundaryKind::moving_wall;
  b[Face::j_hi].velocity = Vec3(1, 0, 0);
  auto c = test::make_case(comm, recipe, p, b);
  test::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0, 0, 0, 0}; });
  return c;
}

FluidParams cavity_params(double re) {
  FluidParams p;
  p.reynolds = re;
  p.beta = 1.0;
  p.eps4_continuity = 1.0 / 32.0;
  p.eps4_momentum = 1.0 / 64.0;
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  return p;
}

TEST(FluidCavity, Re100SteadyConverges) {
  const auto t0 = std::chrono::steady_clock::now();
  auto c = make_cavity(PETSC_COMM_WORLD, 17, cavity_params(100.0));
  c.solver->params().tol_residual_abs = 0.0;
  c.solver->params().tol_divergence = 1e-6;
  const StepReport r = c.solver->solve_steady(20000, 1e-6);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Centreline minimum of u on x = 0.5, z = 0.5 (node 8 of 17 is exactly the centre).
  double umin = 0.0;
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    if (i == 8 && k == 8) umin = std::min(umin, c.solver->state().u(i, j, k));
  });
  double all = 0.0;
  MPI_Allreduce(&umin, &all, 1, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD);
  if (test::root())
    std::printf("[ cavity Re100 ] 17^3: %d pseudo iterations, residual %.3e -> %.3e (drop %.1e), div %.2e, "
                "min u on the vertical centreline %.4f, wall %.2fs\n",
                r.pseudo_iterations, r.residual0, r.residual, r.residual / r.residual0, r.divergence, all, wall);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.residual / r.residual0, 1e-6);
  EXPECT_LT(r.divergence, 1e-6);
  // Plausibility only (coarse grid): the return flow under the lid is of order -0.2.
  EXPECT_LT(all, -0.1);
  EXPECT_GT(all, -0.4);
}

// The same physical steps on PETSC_COMM_WORLD (1 or 2 ranks) and, on rank 0,
// on PETSC_COMM_SELF: every field identical to 1e-10 relative.
TEST(FluidCavity, RankCountDoesNotChangeTheResult) {
  FluidParams p = cavity_params(100.0);
  p.max_pseudo_iterations = 40;
  const int n = 12, steps = 3;
  const double dt = 0.05;
  auto run = [&](MPI_Comm comm, std::vector<int>& iters) {
    auto c = make_cavity(comm, n, p);
    for (int s = 0; s < steps; ++s) iters.push_back(c.solver->step(dt).pseudo_iterations);
    std::array<std::vector<double>, 4> out;
    for (int comp = 0; comp < 4; ++comp) out[comp] = test::gather_natural(c.solver->state()[comp]);
    return out;
  };
  std::vector<int> it_world, it_self;
  const auto world = run(PETSC_COMM_WORLD, it_world);
  if (!test::root()) return;
  const auto self = run(PETSC_COMM_SELF, it_self);
  EXPECT_EQ(it_world, it_self);
  const char* names[4] = {"p", "u", "v", "w"};
  for (int comp = 0; comp < 4; ++comp) {
    double diff = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < self[comp].size(); ++i) {
      diff = std::max(diff, std::fabs(world[comp][i] - self[comp][i]));
      scale = std::max(scale, std::fabs(self[comp][i]));
    }
    std::printf("[ ranks ] %d ranks vs 1: max |%s diff| / max |%s| = %.3e (pseudo iterations %d %d %d)\n",
                mpi_size(PETSC_COMM_WORLD), names[comp], names[comp], diff / scale, it_world[0], it_world[1],
                it_world[2]);
    EXPECT_LE(diff, 1e-10 * scale) << names[comp];
  }
}

}  // namespace
}  // namespace hibmpm
