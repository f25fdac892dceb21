// Free-stream preservation (NUMERICS §1.2): a uniform flow on a randomly
// perturbed curvilinear grid has a round-off residual and stays uniform.
#include <gtest/gtest.h>

#include <cstdint>

#include "fluid/residual.hpp"
#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

// Deterministic per-node pseudo-random number in [-1, 1] (rank independent).
double hash_noise(int i, int j, int k, int c) {
  std::uint64_t h = 1469598103934665603ull;
  for (int v : {i, j, k, c}) h = (h ^ std::uint64_t(v + 1000)) * 1099511628211ull;
  h ^= h >> 29;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 32;
  return double(h % 2000001) / 1000000.0 - 1.0;
}

GridRecipe random_periodic_grid(int n, double amplitude) {
  GridRecipe r = cartesian_grid({n, n, n}, Vec3(0, 0, 0), Vec3(1, 1, 1), {true, true, true});
  const double h = 1.0 / n;
  auto base = r.map;
  r.map = [=](int i, int j, int k) {
    Vec3 x = base(i, j, k);
    for (int c = 0; c < 3; ++c) x[c] += amplitude * h * hash_noise(i, j, k, c);
    return x;
  };
  return r;
}

TEST(FluidFreeStream, UniformFlowOnRandomGridHasRoundOffResidual) {
  FluidParams p;
  p.reynolds = 50.0;
  p.beta = 2.0;
  p.eps4_continuity = 1.0 / 32.0;
  p.eps4_momentum = 1.0 / 64.0;
  const GridRecipe recipe = random_periodic_grid(12, 0.25);
  auto c = test::make_flow_case(PETSC_COMM_WORLD, recipe, p,
                               BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::periodic));
  const std::array<double, 4> q0{0.3, 1.0, -0.5, 0.25};
  test::set_initial(c, [&](const Vec3&) { return q0; });
  EXPECT_LT(c.metrics->gcl_defect(), 1e-13);

  FlowState r(*c.grid, "R_");
  c.solver->compute_residual(r);
  double worst = 0.0;
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const double v = c.metrics->volume(i, j, k);
    for (int comp = 0; comp < 4; ++comp) worst = std::max(worst, std::fabs(r[comp](i, j, k)) / v);
  });
  double all = 0.0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  if (test::root()) std::printf("[ free-stream ] max |R|/V on a 12^3 random grid (25%% h): %.3e\n", all);
  EXPECT_LT(all, 1e-12);

  // A few physical steps of 20 forced pseudo iterations each keep the flow uniform.
  c.solver->params().tol_residual_abs = 0.0;
  c.solver->params().tol_residual_rel = 0.0;
  c.solver->params().max_pseudo_iterations = 20;
  for (int s = 0; s < 3; ++s) EXPECT_EQ(c.solver->step(0.05).pseudo_iterations, 20);
  const double err = test::max_error(c, [&](const Vec3&) { return q0; }, {0, 1, 2, 3});
  if (test::root()) std::printf("[ free-stream ] max |Q - Q0| after 3 steps: %.3e\n", err);
  EXPECT_LT(err, 1e-12);
}

}  // namespace
}  // namespace hibmpm
