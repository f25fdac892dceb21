// The rectilinear specialisation of the flux kernel (Metrics::rectilinear): on a
// stretched Cartesian grid it must give the residual of the general kernel, and
// it must not be chosen on a grid whose faces are not normal to their direction. The
// compatibility correction of closed regions, per region.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid/residual.hpp"
#include "fluid_test_util.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {
namespace {

// max over owned nodes and the four equations of |a - b|, and of |a| (all ranks).
std::array<double, 2> max_difference(const Grid& g, const FlowState& a, const FlowState& b) {
  std::array<double, 2> m{0.0, 0.0};
  for_each(g.owned(), [&](int i, int j, int k) {
    for (int c = 0; c < 4; ++c) {
      m[0] = std::max(m[0], std::fabs(a[c](i, j, k) - b[c](i, j, k)));
      m[1] = std::max(m[1], std::fabs(a[c](i, j, k)));
    }
  });
  MPI_Allreduce(MPI_IN_PLACE, m.data(), 2, MPI_DOUBLE, MPI_MAX, g.comm());
  return m;
}

TEST(Residual, RectilinearKernelGivesTheGeneralKernelsResidualOnAStretchedGrid) {
  FluidParams p = verification::lid_cavity_params(400.0);
  p.eps2 = 0.01;  // the second-difference term of the coarse levels too
  auto c = verification::make_lid_cavity(PETSC_COMM_WORLD, 19, p, 1.5);
  ASSERT_TRUE(c.metrics->rectilinear);
  test::set_initial(c, [](const Vec3& x) {
    return std::array<double, 4>{std::cos(3 * x[0]) * x[1], std::sin(2 * x[1]) * x[2], x[0] * (1 - x[0]) * x[2],
                                 std::sin(5 * x[2]) * x[0]};
  });
  FlowState fast(*c.grid, "fast_"), general(*c.grid, "general_");
  c.solver->compute_residual(fast);
  c.metrics->rectilinear = false;
  c.solver->compute_residual(general);
  c.metrics->rectilinear = true;
  const auto [diff, size] = max_difference(*c.grid, fast, general);
  if (test::root())
    std::printf("[ residual ] rectilinear vs general kernel: max |dR| %.2e of max |R| %.2e\n", diff, size);
  EXPECT_GT(size, 1e-3);
  EXPECT_LT(diff, 1e-13 * size);
}

// Metrics::uniform: the kernels that read the constant face areas, metric terms and volumes give
// the rectilinear kernels' residual, and the same physical step (the BDF term, the local pseudo
// step and the multigrid levels included), on a uniform grid.
TEST(Residual, UniformKernelGivesTheRectilinearKernelsResidualAndStep) {
  FluidParams p = verification::lid_cavity_params(400.0);
  p.multigrid_levels = 2;
  auto cu = verification::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  auto cr = verification::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  ASSERT_TRUE(cu.metrics->uniform);
  cr.metrics->uniform = false;  // the finest level's: the coarse ones stay uniform in both
  FlowState ru(*cu.grid, "ru_"), rr(*cr.grid, "rr_");
  for (auto* c : {&cu, &cr}) {
    test::set_initial(*c, [](const Vec3& x) {
      return std::array<double, 4>{std::cos(3 * x[0]) * x[1], std::sin(2 * x[1]) * x[2], x[0] * (1 - x[0]) * x[2],
                                   std::sin(5 * x[2]) * x[0]};
    });
    c->solver->compute_residual(c == &cu ? ru : rr);
    c->solver->initialize();
    for (int n = 0; n < 2; ++n) c->solver->step(0.05);
  }
  const FlowState &qu = cu.solver->state(), &qr = cr.solver->state();
  const auto [rdiff, rsize] = max_difference(*cu.grid, ru, rr);
  const auto [qdiff, qsize] = max_difference(*cu.grid, qu, qr);
  if (test::root())
    std::printf(
        "[ residual ] uniform vs rectilinear kernel: max |dR| %.2e of %.2e, after 2 steps max |dQ| %.2e of %.2e\n",
        rdiff, rsize, qdiff, qsize);
  EXPECT_GT(rsize, 1e-3);
  EXPECT_LT(rdiff, 1e-13 * rsize);
  EXPECT_GT(qsize, 1e-2);
  EXPECT_LT(qdiff, 1e-10 * qsize);
}

TEST(Residual, GridsWithObliqueFacesUseTheGeneralKernel) {
  GridRecipe r = cartesian_grid({10, 10, 10}, Vec3(0, 0, 0), Vec3(1, 1, 1), {true, true, true});
  const Grid straight(PETSC_COMM_WORLD, r.layout, r.map);
  EXPECT_TRUE(Metrics(straight).rectilinear);
  const auto base = r.map;
  r.map = [=](int i, int j, int k) {
    Vec3 x = base(i, j, k);
    x[0] += 0.02 * std::sin(2 * M_PI * x[1]);  // shears the x faces
    return x;
  };
  const Grid sheared(PETSC_COMM_WORLD, r.layout, r.map);
  EXPECT_FALSE(Metrics(sheared).rectilinear);
}

// Per-region compatibility correction (two-sided membranes, NUMERICS §2.4 and §2.10): after
// remove_mass_imbalance the continuity residuals of every enclosed region sum to zero, and those
// of region 0 too unless an open face fixes its pressure (then they are left alone).
TEST(Residual, MassImbalanceIsRemovedPerRegion) {
  GridRecipe r = cartesian_grid({13, 11, 9}, Vec3(0, 0, 0), Vec3(1, 1, 1), {false, false, false});
  const Grid g(PETSC_COMM_WORLD, r.layout, r.map);
  const Metrics m(g);
  NodeFlags flags(g);
  test::mark_three_fluid_regions(flags);
  ASSERT_EQ(flags.region_count(), 3);
  const std::vector<double> volumes = fluid_volumes(m, flags);
  ASSERT_EQ(volumes.size(), 3u);
  for (bool open : {false, true}) {
    FlowState res(g, "res_");
    for_each(g.owned(), [&](int i, int j, int k) { res.p(i, j, k) = 1.0 + std::sin(i + 2.0 * j + 3.0 * k); });
    std::vector<double> before(3, 0.0), after(3, 0.0);
    auto sums = [&](std::vector<double>& out) {
      std::fill(out.begin(), out.end(), 0.0);
      for_each(g.owned(), [&](int i, int j, int k) {
        if (flags(i, j, k) == NodeKind::fluid) out[flags.region(g.offset(i, j, k))] += res.p(i, j, k);
      });
      MPI_Allreduce(MPI_IN_PLACE, out.data(), 3, MPI_DOUBLE, MPI_SUM, g.comm());
    };
    sums(before);
    remove_mass_imbalance(m, flags, volumes, open, res);
    sums(after);
    EXPECT_GT(std::fabs(before[1]), 1.0);
    EXPECT_NEAR(after[1], 0.0, 1e-12 * std::fabs(before[1]));
    EXPECT_NEAR(after[2], 0.0, 1e-12 * std::fabs(before[2]));
    if (open)
      EXPECT_EQ(after[0], before[0]);
    else
      EXPECT_NEAR(after[0], 0.0, 1e-12 * std::fabs(before[0]));
  }
}

}  // namespace
}  // namespace hibmpm
