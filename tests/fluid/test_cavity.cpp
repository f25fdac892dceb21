// Lid-driven cubic cavity: steady convergence at Re = 100 (coarse grid), and
// 1 vs 2 ranks giving identical fields after a few physical steps. The set-up
// is verification::make_lid_cavity, shared with the validation cases
// cavity_re100 and cavity_re1000.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fluid_test_util.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

TEST(FluidCavity, Re100SteadyConverges) {
  vf::CavitySetup s;
  s.n = 17;
  s.params = vf::lid_cavity_params(100.0);
  s.params.tol_residual_abs = 0.0;
  s.params.tol_divergence = 1e-6;
  s.max_iterations = 20000;
  s.relative_drop = 1e-6;
  const vf::CavityRun run = vf::lid_cavity_run(PETSC_COMM_WORLD, s);
  const StepReport& r = run.run.report;
  // Centreline minimum of u on x = 0.5, z = 0.5 (node 8 of 17 is exactly the centre).
  const double umin = *std::min_element(run.profiles.u.begin(), run.profiles.u.end());
  if (test::root())
    std::printf("[ cavity Re100 ] 17^3: %d pseudo iterations, residual %.3e -> %.3e (drop %.1e), div %.2e, "
                "min u on the vertical centreline %.4f, wall %.2fs\n",
                r.pseudo_iterations, r.residual0, r.residual, r.residual / r.residual0, r.divergence, umin,
                run.run.wall_seconds);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.residual / r.residual0, 1e-6);
  EXPECT_LT(r.divergence, 1e-6);
  // Plausibility only (coarse grid): the return flow under the lid is of order -0.2.
  EXPECT_LT(umin, -0.1);
  EXPECT_GT(umin, -0.4);
}

// The same physical steps on PETSC_COMM_WORLD (1 or 2 ranks) and, on rank 0,
// on PETSC_COMM_SELF: every field identical to 1e-10 relative, with the
// single-grid iteration (n = 12 cannot be coarsened) and with FAS multigrid
// (n = 17: 17, 9, 5), whose coarse levels follow the fine decomposition.
class FluidCavityRanks : public ::testing::TestWithParam<int> {};

TEST_P(FluidCavityRanks, RankCountDoesNotChangeTheResult) {
  FluidParams p = vf::lid_cavity_params(100.0);
  p.max_pseudo_iterations = 40;
  const int n = GetParam(), steps = 3;
  const double dt = 0.05;
  auto run = [&](MPI_Comm comm, std::vector<int>& iters) {
    auto c = vf::make_lid_cavity(comm, n, p);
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
    const auto [diff, scale] = test::max_difference(world[comp], self[comp]);
    std::printf("[ ranks ] %d ranks vs 1: max |%s diff| / max |%s| = %.3e (pseudo iterations %d %d %d)\n",
                mpi_size(PETSC_COMM_WORLD), names[comp], names[comp], diff / scale, it_world[0], it_world[1],
                it_world[2]);
    EXPECT_LE(diff, 1e-10 * scale) << names[comp];
  }
}

INSTANTIATE_TEST_SUITE_P(SingleGridAndMultigrid, FluidCavityRanks, ::testing::Values(12, 17));

// The pseudo-iteration observer (output.pseudo_history) sees every convergence test of a solve:
// iterates 0 .. N of a step reported with N iterations, its last record the step's report, and
// the same record on every rank, with the worst node's position from the rank that owns it.
TEST(FluidCavity, IterationObserverSeesEveryConvergenceTestOnEveryRank) {
  FluidParams p = vf::lid_cavity_params(100.0);
  p.max_pseudo_iterations = 400;
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  std::vector<PseudoIterationRecord> seen;
  c.solver->set_iteration_observer([&](const PseudoIterationRecord& r) { seen.push_back(r); });
  for (int step = 0; step < 2; ++step) {
    seen.clear();
    const StepReport rep = c.solver->step(0.05);
    ASSERT_EQ(int(seen.size()), rep.pseudo_iterations + 1);
    for (int m = 0; m <= rep.pseudo_iterations; ++m) {
      const PseudoIterationRecord& r = seen[m];
      EXPECT_EQ(r.iteration, m);
      EXPECT_DOUBLE_EQ(r.reference, rep.residual0);
      EXPECT_EQ(r.converged, m == rep.pseudo_iterations && rep.converged);
      EXPECT_EQ(std::isnan(r.update), m == 0);
      // One record, bit for bit, on every rank.
      double mine[5] = {r.residual, r.divergence, r.worst_x[0], r.worst_x[1], r.worst_x[2]}, lo[5], hi[5];
      MPI_Allreduce(mine, lo, 5, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD);
      MPI_Allreduce(mine, hi, 5, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
      for (int q = 0; q < 5; ++q) EXPECT_EQ(lo[q], hi[q]) << "iteration " << m << ", entry " << q;
      const Grid& g = *c.grid;
      if (g.owned().contains(r.worst[0], r.worst[1], r.worst[2])) {
        EXPECT_TRUE(c.solver->flags().is_fluid(g.offset(r.worst[0], r.worst[1], r.worst[2])));
        EXPECT_EQ(r.worst_x, g.x(r.worst[0], r.worst[1], r.worst[2]));
      }
    }
    EXPECT_EQ(seen.front().residual, rep.residual0);
    EXPECT_EQ(seen.back().residual, rep.residual);
    EXPECT_EQ(seen.back().divergence, rep.divergence);
    EXPECT_EQ(seen.back().update, rep.update);
    if (test::root())
      std::printf("[ observer ] step %d: %zu records, residual %.2e -> %.2e, last worst node (%d, %d, %d)\n", step + 1,
                  seen.size(), seen.front().residual, seen.back().residual, seen.back().worst[0], seen.back().worst[1],
                  seen.back().worst[2]);
  }
}

// A coupling sub-iteration re-solves the step from the last iterate. With the first solve's
// residual as the reference of the momentum test it stops at the accuracy that solve reached;
// without it, the relative test would take another factor rel_tol off an already small residual.
TEST(FluidCavity, AStepRestartedFromItsIterateStopsAtTheFirstSolvesAccuracy) {
  FluidParams p = vf::lid_cavity_params(100.0);
  p.max_pseudo_iterations = 400;
  p.tol_residual_abs = 0.0;
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 17, p);
  const double dt = 0.05;
  c.solver->step(dt);  // a BDF2 step follows
  FlowState qn(*c.grid, "qn"), qnm1(*c.grid, "qnm1"), guess(*c.grid, "guess"), first(*c.grid, "first");
  qn.copy_from(c.solver->level_n());
  qnm1.copy_from(c.solver->level_nm1());
  const FluidHistory history = c.solver->history();
  const double t0 = c.solver->time();
  const int steps0 = c.solver->step_count();
  const StepReport once = c.solver->step(dt);
  first.copy_from(c.solver->state());
  c.solver->params().extrapolate_guess = false;  // start from the iterate, as the coupling does
  auto again = [&](double reference) {
    guess.copy_from(first);
    c.solver->restore(guess, qn, qnm1, history, t0, steps0);
    return c.solver->step(dt, reference);
  };
  const StepReport with_reference = again(once.residual0);
  double change = 0.0, scale = 0.0;
  for (int comp = 1; comp < 4; ++comp) {
    const test::FieldDifference d =
        test::max_difference(test::gather_natural(c.solver->state()[comp]), test::gather_natural(first[comp]));
    change = std::max(change, d.diff);
    scale = std::max(scale, d.scale);
  }
  const StepReport own_start = again(0.0);
  if (test::root())
    std::printf(
        "[ restart ] first solve %d iterations (residual %.2e -> %.2e); again from its iterate: %d with "
        "the first residual as reference, %d relative to its own start (%.2e -> %.2e)\n",
        once.pseudo_iterations, once.residual0, once.residual, with_reference.pseudo_iterations,
        own_start.pseudo_iterations, own_start.residual0, own_start.residual);
  ASSERT_TRUE(once.converged && with_reference.converged && own_start.converged);
  EXPECT_LE(with_reference.residual, p.tol_residual_rel * once.residual0);
  EXPECT_LT(with_reference.pseudo_iterations, own_start.pseudo_iterations / 2);
  EXPECT_LE(change, 1e-3 * scale);  // the re-solve moves the converged velocity by less than the step's tolerance
}

}  // namespace
}  // namespace hibmpm
