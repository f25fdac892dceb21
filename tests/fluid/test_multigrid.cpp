// FAS multigrid in pseudo time: the transfer operators on their own (exact
// for the fields they must reproduce, on 1 and 2 ranks) and unsteady steps
// that match the single grid. The steady comparisons on larger grids are in
// test_multigrid_cavity.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid/multigrid.hpp"
#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

// A cavity grid (odd node counts) and its first coarse level, as Multigrid builds it.
struct TwoLevels {
  vf::FlowCase fine;
  std::unique_ptr<Multigrid> mg;
};

TEST(MultigridTransfers, CoarseLevelsHalveEveryDirection) {
  FluidParams p = vf::lid_cavity_params(100.0);
  p.multigrid_levels = 10;
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 33, p);
  EXPECT_EQ(c.solver->multigrid_levels(), 4);  // 33 -> 17 -> 9 -> 5
  Multigrid mg(*c.grid, c.solver->boundaries(), 10);
  const auto sizes = mg.coarse_sizes();
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_EQ(sizes[0], (Int3{17, 17, 17}));
  EXPECT_EQ(sizes[2], (Int3{5, 5, 5}));
  // An even node count in a non-periodic direction cannot be halved.
  auto even = vf::make_lid_cavity(PETSC_COMM_WORLD, 12, p);
  EXPECT_EQ(even.solver->multigrid_levels(), 1);
}

// Injection then trilinear prolongation reproduce a linear field exactly;
// full weighting of a uniform volume-integrated residual is 8 times it.
TEST(MultigridTransfers, ExactForLinearFieldsOnAnyRankCount) {
  FluidParams p = vf::lid_cavity_params(100.0);
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  Multigrid mg(*c.grid, c.solver->boundaries(), 2);
  ASSERT_EQ(mg.level_count(), 2);
  const Grid& fg = *c.grid;
  // The coarse grid of the hierarchy, rebuilt here with the same layout rule.
  GridLayout cl = fg.layout();
  cl.n = {9, 9, 9};
  const auto own = fg.ownership();
  for (int d = 0; d < 3; ++d) {
    int s = 0;
    for (int m : own[d]) {
      cl.ownership[d].push_back((s + m + 1) / 2 - (s + 1) / 2);
      s += m;
    }
  }
  Grid cg(fg.comm(), cl, [&](int i, int j, int k) { return fg.x(2 * i, 2 * j, 2 * k); });
  auto linear = [](const Vec3& x, int comp) { return 1.0 + comp + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2]; };

  FlowState coarse(cg, "c_"), fine(fg, "f_");
  NodeFlags fine_flags(fg);
  for_each(cg.ghosted(), [&](int i, int j, int k) {
    for (int comp = 0; comp < 4; ++comp) coarse[comp](i, j, k) = linear(cg.x(i, j, k), comp);
  });
  fine.fill(0.0);
  prolong_correction(coarse, fine_flags, fine);
  double err = 0.0;
  for_each(fg.owned(), [&](int i, int j, int k) {
    if (!fine_flags.is_fluid(fg.offset(i, j, k))) return;
    for (int comp = 0; comp < 4; ++comp) err = std::max(err, std::fabs(fine[comp](i, j, k) - linear(fg.x(i, j, k), comp)));
  });
  EXPECT_LT(test::global_max(err), 1e-13);

  FlowState fine_state(fg, "s_"), injected(cg, "i_");
  for_each(fg.owned(), [&](int i, int j, int k) {
    for (int comp = 0; comp < 4; ++comp) fine_state[comp](i, j, k) = linear(fg.x(i, j, k), comp);
  });
  inject_state(fine_state, injected);
  double inj = 0.0;
  for_each(cg.owned(), [&](int i, int j, int k) {
    for (int comp = 0; comp < 4; ++comp) inj = std::max(inj, std::fabs(injected[comp](i, j, k) - linear(cg.x(i, j, k), comp)));
  });
  EXPECT_EQ(test::global_max(inj), 0.0);

  FlowState r(fg, "r_"), rc(cg, "rc_");
  r.fill(1.5);
  r.exchange();
  NodeFlags coarse_flags(cg);
  restrict_residual(r, coarse_flags, rc);
  double dev = 0.0;
  for_each(cg.owned(), [&](int i, int j, int k) {
    const bool fluid = coarse_flags.is_fluid(cg.offset(i, j, k));
    for (int comp = 0; comp < 4; ++comp) dev = std::max(dev, std::fabs(rc[comp](i, j, k) - (fluid ? 12.0 : 0.0)));
  });
  EXPECT_LT(test::global_max(dev), 1e-14);
}

// Two bodies on a coarse level: A one cell above the floor (a single layer of fluid nodes
// between its IB nodes and the wall), B beside A with one fluid node between their IB nodes
// along x. Exactly those gap nodes are frozen; a node beside a body with fluid beyond it (B's
// side towards the wall i = 16, two nodes away) is not.
TEST(MultigridTransfers, FreezesTheFluidNodesOfAGapOneCoarseCellWide) {
  FluidParams p = vf::lid_cavity_params(100.0);
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  const Grid& g = *c.grid;
  const auto in_a = [](int i, int j, int k) { return i >= 4 && i <= 8 && j >= 4 && j <= 8 && k >= 3 && k <= 8; };
  const auto in_b = [](int i, int j, int k) { return i == 12 && j >= 4 && j <= 8 && k >= 3 && k <= 8; };
  const auto solid = [&](int i, int j, int k) { return in_a(i, j, k) || in_b(i, j, k); };
  NodeFlags flags(g);
  for_each(g.owned(), [&](int i, int j, int k) {
    const bool face_neighbour = solid(i + 1, j, k) || solid(i - 1, j, k) || solid(i, j + 1, k) || solid(i, j - 1, k) ||
                                solid(i, j, k + 1) || solid(i, j, k - 1);
    if (flags(i, j, k) != NodeKind::fluid) return;  // the walls
    if (solid(i, j, k))
      flags.set(i, j, k, NodeKind::solid);
    else if (face_neighbour)
      flags.set(i, j, k, NodeKind::ib);
  });
  flags.exchange();
  const NodeFlags before = flags;
  freeze_pinched_nodes(flags);
  // Under A and B (wall below, IB above), and the column i = 10 between A's IB at i = 9 and
  // B's at i = 11.
  const auto gap = [](int i, int j, int k) {
    const bool rows = j >= 4 && j <= 8;
    const bool floor = k == 1 && ((i >= 4 && i <= 8) || i == 12);
    const bool between = i == 10 && k >= 3 && k <= 8;
    return rows && (floor || between);
  };
  double frozen = 0.0, wrong = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    if (gap(i, j, k)) {
      frozen += 1.0;
      if (before(i, j, k) != NodeKind::fluid || flags(i, j, k) != NodeKind::ib) wrong += 1.0;
    } else if (flags(i, j, k) != before(i, j, k)) {
      wrong += 1.0;
    }
  });
  double all[2] = {0.0, 0.0}, local[2] = {frozen, wrong};
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_EQ(all[0], 25.0 + 5.0 + 30.0);
  EXPECT_EQ(all[1], 0.0);
}

// Dual time stepping with multigrid in pseudo time: the same physical steps
// as the single grid, to the per-step convergence tolerance.
// Per-step tests tightened to `tol` (velocity update to `update_tol`), `steps` physical steps of dt
// on an n^3 cavity, each converged; the pseudo iterations of all steps in `iterations`.
vf::VelocitySnapshot cavity_steps(FluidParams p, int n, int steps, double dt, double tol, double update_tol,
                                  int& iterations) {
  p.max_pseudo_iterations = 2000;
  p.tol_residual_rel = tol;
  p.tol_residual_abs = 0.0;
  p.tol_divergence = tol;
  p.tol_update = update_tol;
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, n, p);
  iterations = 0;
  for (int s = 0; s < steps; ++s) {
    const StepReport r = c.solver->step(dt);
    EXPECT_TRUE(r.converged);
    iterations += r.pseudo_iterations;
  }
  return vf::velocity_snapshot(c);
}

TEST(MultigridCavity, UnsteadyStepsMatchSingleGrid) {
  auto run = [](int levels, int& iterations) {
    FluidParams p = vf::lid_cavity_params(100.0);
    p.multigrid_levels = levels;
    return cavity_steps(p, 9, 3, 0.1, 1e-9, 1e-12, iterations);  // 9^3 -> 5^3
  };
  int it1 = 0, it3 = 0;
  const auto a = run(1, it1), b = run(2, it3);
  const vf::ErrorNorms d = vf::snapshot_difference(PETSC_COMM_WORLD, a, b);
  if (test::root())
    std::printf("[ multigrid ] 3 steps dt = 0.1: %d single-grid iterations, %d multigrid cycles; max diff %.2e\n", it1,
                it3, d.max);
  EXPECT_LT(d.max, 1e-8);
}

// The regimes of the automatic choice (docs/theory.md §7a), with the numbers of the cases that
// set it: the cavity start-up of bench/pseudo_iterations.py on 97^3 (beta 10, dt = 1/96, BDF2,
// coarsest 7^3 of spacing 1/6) is diffusive there; ten Cate E4 on the paper's grid (beta 52,
// dt = 0.209 d/U, coarsest spacing 4/15 d, 40 cells) is acoustic; a steady problem has a0 = 0.
TEST(MultigridCoarsest, AutomaticIterationsFollowTheRegimeOfTheCoarsestLevel) {
  EXPECT_EQ(auto_coarsest_iterations(10.0, 1.5 * 96.0, 1.0 / 6.0, 6, 2.0), 14);
  EXPECT_EQ(auto_coarsest_iterations(10.0, 1.5 * 48.0, 1.0 / 6.0, 6, 2.0), 1);  // 49^3: rho = 0.26
  EXPECT_EQ(auto_coarsest_iterations(52.0, 1.5 / 0.209, 4.0 / 15.0, 40, 2.0), 1);
  EXPECT_EQ(auto_coarsest_iterations(10.0, 0.0, 1.0 / 6.0, 6, 2.0), 1);
  EXPECT_EQ(auto_coarsest_iterations(10.0, 1e6, 1.0 / 6.0, 6, 2.0), 50);
}

// A dual-time step much shorter than the coarsest cells' acoustic time (dt sqrt(beta) = h/8 on
// a coarsest level of spacing 4h): the smooth pressure modes relax there like a diffusion with
// a small step, and one coarsest iteration a cycle leaves them to the cycles. More iterations
// there (at the lower CFL that repeated iterations need), fixed or chosen automatically, take
// fewer cycles to the same steps (1017 against 656 with ten when written).
TEST(MultigridCavity, CoarsestIterationsTakeFewerCyclesToTheSameSteps) {
  auto run = [](int coarsest_iterations, int& cycles) {
    FluidParams p = vf::lid_cavity_params(100.0);
    p.beta = 1.0;
    p.residual_smoothing = false;
    p.cfl = 2.8;
    p.multigrid_levels = 3;  // 17^3 -> 9^3 -> 5^3
    p.multigrid_coarsest_iterations = coarsest_iterations;
    return cavity_steps(p, 17, 2, 1.0 / 128.0, 1e-5, 1e-9, cycles);
  };
  int one = 0, ten = 0, automatic = 0;
  const auto a = run(1, one), b = run(10, ten), c = run(0, automatic);
  const vf::ErrorNorms d = vf::snapshot_difference(PETSC_COMM_WORLD, a, b);
  const vf::ErrorNorms e = vf::snapshot_difference(PETSC_COMM_WORLD, a, c);
  if (test::root())
    std::printf(
        "[ multigrid ] 17^3, 2 steps dt = h/8: %d cycles with 1 coarsest iteration, %d with 10, %d with the "
        "automatic choice; max diff %.2e, %.2e\n",
        one, ten, automatic, d.max, e.max);
  EXPECT_LT(d.max, 1e-5);
  EXPECT_LT(e.max, 1e-5);
  EXPECT_LT(ten, 0.8 * one);
  EXPECT_LT(automatic, 0.8 * one);
}

}  // namespace
}  // namespace hibmpm
