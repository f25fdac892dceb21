// The balance force on a moving body (ImmersedBodies::momentum_wrenches): Galilean invariance.
// The steady flow past a fixed sphere, shifted by -U, is the flow around the same sphere
// translating at -U through fluid at rest; the discrete solution keeps its drag only if the
// balance counts the momentum the body's moving node set sweeps up.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"
#include "ib/immersed_bodies.hpp"
#include "ib/verification.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

TEST(MomentumForces, ATranslatingSphereFeelsTheDragOfTheSameSphereInAStream) {
  // Re 20 on d = 1, d/h 6 in a band around the path, slip sides at +-3 d.
  const double re = 20.0, h_req = 1.0 / 6.0, W = 1.0;
  std::array<vf::BandAxis, 3> ax{vf::band_axis(-4, 6, -1.5, 1.5, h_req, 0.15, 1.0 / 16.0, 4),
                                 vf::band_axis(-3, 3, -0.75, 0.75, h_req, 0.15, 1.0 / 16.0, 4),
                                 vf::band_axis(-3, 3, -0.75, 0.75, h_req, 0.15, 1.0 / 16.0, 4)};
  const GridRecipe recipe = cartesian_grid({ax[0].nodes, ax[1].nodes, ax[2].nodes}, Vec3(-4, -3, -3), Vec3(6, 3, 3),
                                           {false, false, false}, {ax[0].stretch, ax[1].stretch, ax[2].stretch});
  const double h = std::max({ax[0].h, ax[1].h, ax[2].h});
  FluidParams p = vf::lid_cavity_params(re);
  p.tol_residual_abs = 0.0;
  p.tol_divergence = 1e-6;
  p.multigrid_levels = 3;
  p.ib_volume_flux_correction = true;
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::slip);
  b[Face::i_lo].kind = BoundaryKind::inflow_uniform;
  b[Face::i_lo].velocity = Vec3(1, 0, 0);
  b[Face::i_hi].kind = BoundaryKind::outflow;
  vf::FlowCase c = vf::make_flow_case(PETSC_COMM_WORLD, recipe, p, b);
  ImmersedBodiesOptions o;
  o.reconstruction.profile = ReconstructionOptions::Profile::quadratic;
  o.reconstruction.require_all_fluid = false;
  o.search_radius = 2.0 * h;
  const SurfaceMesh sphere = icosphere(int(std::ceil(0.6 / (0.7 * h))), 0.5);
  std::vector<PrescribedMotion> at_rest(1), translating(1);
  translating[0].velocity = Vec3(-W, 0, 0);

  ImmersedBodies fixed(*c.grid, {sphere}, at_rest, o);
  fixed.update(*c.solver, 0.0);
  vf::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 1.0, 0.0, 0.0}; });
  ASSERT_TRUE(c.solver->solve_steady(2000, 1e-7).converged);
  const double q = std::numbers::pi / 8.0;  // rho U^2 pi d^2 / 8
  const double cd_fixed = fixed.momentum_wrenches(*c.solver)[0].force[0] / q;

  // The same flow in the frame of the fluid far away: stream 1 - W, the sphere at -W.
  FlowState& s = c.solver->state();
  for_each(c.grid->owned(), [&](int i, int j, int k) { s[1](i, j, k) -= W; });
  c.solver->boundaries()[Face::i_lo].velocity = Vec3(1 - W, 0, 0);
  c.solver->initialize();
  ImmersedBodies moving(*c.grid, {sphere}, translating, o);
  moving.update(*c.solver, 0.0);
  const double dt = 0.5 * h / W;  // half a cell per step
  FluidParams& pu = c.solver->params();
  pu.beta = std::pow(1.5 / dt, 2);
  pu.eps4_momentum = 0.0;  // docs/fsi.md: the sqrt(beta)-scaled momentum dissipation
  pu.max_pseudo_iterations = 400;
  pu.tol_residual_rel = 1e-4;
  pu.tol_divergence = 1e-5;
  pu.tol_update = 1e-7;
  // The impulsive change of frame rings for a few steps; then the drag is steady up to the
  // alternation of the classification as the body crosses the grid.
  double mean = 0.0, lo = 1e30, hi = -1e30;
  const int steps = 10, settle = 4;
  for (int n = 1; n <= steps; ++n) {
    moving.update(*c.solver, n * dt);
    c.solver->step(dt);
    if (n <= settle) continue;
    const double cd = moving.momentum_wrenches(*c.solver)[0].force[0] / q;
    mean += cd / (steps - settle);
    lo = std::min(lo, cd);
    hi = std::max(hi, cd);
  }
  // Measured: fixed 3.22, translating 3.06-3.17 (without the swept momentum 2.2, 30 % low).
  EXPECT_NEAR(mean / cd_fixed, 1.0, 0.06) << "fixed " << cd_fixed << " translating " << mean;
  EXPECT_LT((hi - lo) / mean, 0.06) << lo << " .. " << hi;
}

}  // namespace
}  // namespace hibmpm
