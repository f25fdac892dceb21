// The residual-smoothing fallback of FluidSolver::step: an unsmoothed dual-time step that
// blows up or stalls is redone from its start with smoothing, which then stays on. The
// lid-driven cavity's multigrid iteration converges unsmoothed up to CFL 5 and blows up at
// CFL 6; smoothed, CFL 4 converges.
#include <gtest/gtest.h>

#include <string>

#include "fluid_test_util.hpp"
#include "util/errors.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

FluidParams cavity_params(bool smoothing, double cfl, double fallback_cfl, int max_iterations = 400) {
  FluidParams p = vf::lid_cavity_params(100.0);
  p.multigrid_levels = 2;
  p.residual_smoothing = smoothing;
  p.cfl = cfl;
  p.smoothing_fallback_cfl = fallback_cfl;
  p.max_pseudo_iterations = max_iterations;
  p.tol_residual_rel = 1e-6;
  p.tol_divergence = 1e-6;
  p.tol_update = 1e-9;
  return p;
}

TEST(SmoothingFallback, OffTheUnstableIterationStopsTheRun) {
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 9, cavity_params(false, 6.0, 0.0));
  EXPECT_THROW(c.solver->step(0.1), NumericalError);
}

TEST(SmoothingFallback, RedoesTheFailedStepSmoothedAndMatchesASmoothedRun) {
  auto run = [](const FluidParams& p, int& first_step_iterations) {
    auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 9, p);
    for (int s = 0; s < 3; ++s) {
      const StepReport r = c.solver->step(0.1);
      EXPECT_TRUE(r.converged) << "step " << s + 1;
      if (s == 0) first_step_iterations = r.pseudo_iterations;
    }
    return std::make_pair(vf::velocity_snapshot(c), std::move(c));
  };
  int smoothed_its = 0, fallback_its = 0;
  auto [reference, smoothed] = run(cavity_params(true, 4.0, 0.0), smoothed_its);
  auto [redone, fell_back] = run(cavity_params(false, 6.0, 4.0), fallback_its);
  EXPECT_FALSE(smoothed.solver->smoothing_fallback().has_value());
  const auto& f = fell_back.solver->smoothing_fallback();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->step, 1);
  EXPECT_EQ(f->start_time, 0.0);
  EXPECT_GT(f->failed_iterations, 0);
  EXPECT_NE(f->reason.find("blow-up"), std::string::npos) << f->reason;
  EXPECT_TRUE(fell_back.solver->params().residual_smoothing);
  EXPECT_EQ(fell_back.solver->params().cfl, 4.0);
  // The redone step starts from the failed attempt's initial iterate: the smoothed run's steps,
  // its pseudo iterations counted on top.
  EXPECT_EQ(fallback_its, smoothed_its + f->failed_iterations);
  const vf::ErrorNorms d = vf::snapshot_difference(PETSC_COMM_WORLD, reference, redone);
  EXPECT_LT(d.max, 1e-12);
}

// Stopped by the iteration cap while diverging, not yet a blow-up: at CFL 6 the residual falls
// for 19 iterations, to 1e-4 of its first, and then grows by about 19 % an iteration (29 times
// its smallest at the 40th). Redone, once.
TEST(SmoothingFallback, AStepStillDivergingAtTheCapFallsBackOnce) {
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 9, cavity_params(false, 6.0, 4.0, 40));
  const StepReport r = c.solver->step(0.1);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.pseudo_iterations, 80);
  const auto& f = c.solver->smoothing_fallback();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->failed_iterations, 40);
  EXPECT_NE(f->reason.find("times its smallest"), std::string::npos) << f->reason;
  EXPECT_EQ(c.solver->params().cfl, 4.0);
  // Taken once: the next unconverged step is not redone.
  EXPECT_EQ(c.solver->step(0.1).pseudo_iterations, 40);
  EXPECT_EQ(c.solver->smoothing_fallback()->step, 1);
}

// Stopped by the cap with a falling residual: left unconverged, unsmoothed.
TEST(SmoothingFallback, AStepConvergingSlowlyIsNotRedone) {
  auto c = vf::make_lid_cavity(PETSC_COMM_WORLD, 9, cavity_params(false, 2.0, 4.0, 3));
  const StepReport r = c.solver->step(0.1);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.residual, r.residual0);
  EXPECT_EQ(r.pseudo_iterations, 3);
  EXPECT_FALSE(c.solver->smoothing_fallback().has_value());
  EXPECT_FALSE(c.solver->params().residual_smoothing);
}

}  // namespace
}  // namespace hibmpm
