// FSI coupling of rigid bodies (coupling/fsi.hpp): Aitken's relaxation on a fixed point the
// plain iteration cannot solve, and spheres released from rest in a closed box of fluid. Their
// first motion is set by the added mass: (m + m_a) A = (m - rho_f V) g. The discrete m_a of an
// IB sphere at d/h = 8 is 1.34 rho_f V, well above the potential-flow 0.56 with these walls (the
// no-slip reconstruction drags a layer of about one cell along; docs/fsi.md), so the tests
// measure it on a heavy sphere and check that a light one, which only the strongly coupled
// scheme can follow, obeys the same balance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/fsi.hpp"
#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"

namespace hibmpm {
namespace {

TEST(AitkenRelaxation, SolvesAFixedPointThePlainIterationCannot) {
  // G(x) = b - A x with eigenvalues -1.8 and -0.5: the plain iteration x <- G(x) diverges.
  auto G = [](const std::vector<double>& x) { return std::vector<double>{1.0 - 1.8 * x[0], 2.0 - 0.5 * x[1]}; };
  const std::vector<double> exact{1.0 / 2.8, 2.0 / 1.5};
  AitkenRelaxation aitken(0.5);
  std::vector<double> x{0.0, 0.0};
  int it = 0;
  for (; it < 50; ++it) {
    const std::vector<double> g = G(x);
    const std::vector<double> r{g[0] - x[0], g[1] - x[1]};
    if (std::hypot(r[0], r[1]) < 1e-12) break;
    const double w = aitken.factor(r);
    x[0] += w * r[0], x[1] += w * r[1];
  }
  EXPECT_LT(it, 30);
  EXPECT_NEAR(x[0], exact[0], 1e-10);
  EXPECT_NEAR(x[1], exact[1], 1e-10);
}

struct Release {
  double acceleration = 0.0;        // mean dV_z/dt over the run
  double weight = 0.0, mass = 0.0;  // net weight (m - rho_f V) |g| and m
  double max_change = 0.0;          // largest interface change at the end of a step
  int fluid_solves = 0, steps = 0;
  bool converged = true;
};

// Sphere of radius 0.5 at rest in the middle of the box [-1.5, 1.5]^3 (no-slip walls, 25^3
// nodes, d/h = 8), gravity -z, Re = 100 on the radius-free units, released at t = 0 and followed
// for 6 steps of 0.02. No momentum dissipation: the cell Reynolds number stays below 1.
Release release_sphere(double density_ratio, CouplingScheme scheme) {
  const int n = 25;
  const GridRecipe r =
      cartesian_grid({n - 1, n - 1, n - 1}, Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), {false, false, false});
  const double dt = 0.02;
  FluidParams p = verification::lid_cavity_params(100.0);
  p.eps4_momentum = 0.0;
  p.multigrid_levels = 3;
  p.beta = std::pow(1.5 / dt, 2);
  p.tol_residual_abs = 0.0;
  p.tol_residual_rel = 1e-4;
  p.tol_divergence = 1e-6;
  p.tol_update = 1e-8;
  p.ib_volume_flux_correction = true;
  verification::FlowCase c = verification::make_flow_case(
      PETSC_COMM_WORLD, r, p, BoundaryConditions::all(r.layout.periodic, BoundaryKind::no_slip));
  const SurfaceMesh sphere = icosphere(8, 0.5);
  ImmersedBodiesOptions opt;
  opt.search_radius = 2.0 * 3.0 / (n - 1);
  opt.reconstruction.profile = ReconstructionOptions::Profile::quadratic;
  opt.reconstruction.require_all_fluid = false;
  ImmersedBodies ib(*c.grid, {sphere}, std::vector<PrescribedMotion>(1), opt);
  const double volume = enclosed_volume(sphere.vertices, sphere.triangles);
  FreeRigidBody body{0, RigidBody(sphere, solid_mass_properties(sphere, density_ratio)), volume, 0.5};
  CouplingOptions copt;
  copt.scheme = scheme;
  copt.tolerance = 1e-4;
  RigidBodyCoupling fsi(ib, {body}, Vec3(0, 0, -1), copt);
  fsi.place_bodies();
  ib.update(*c.solver, 0.0);
  verification::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  Release out;
  out.steps = 6;
  for (int s = 1; s <= out.steps; ++s) {
    const CouplingReport rep = fsi.step(*c.solver, dt);
    out.fluid_solves += rep.iterations;
    out.converged = out.converged && rep.converged;
    out.max_change = std::max(out.max_change, rep.interface_change);
  }
  out.mass = fsi.body(0).body.mass();
  out.weight = (out.mass - volume) * 1.0;
  out.acceleration = -fsi.body(0).body.velocity()[2] / (out.steps * dt);
  return out;
}

// The heavy sphere with the strong scheme serves both tests.
const Release& heavy_strong() {
  static const Release r = release_sphere(8.0, CouplingScheme::strong);
  return r;
}

TEST(RigidBodyCoupling, StrongAndExplicitSchemesAgreeOnAHeavySphere) {
  const Release& strong = heavy_strong();
  const Release expl = release_sphere(8.0, CouplingScheme::explicit_staggered);
  EXPECT_TRUE(strong.converged);
  EXPECT_LE(strong.max_change, 1e-4);
  EXPECT_EQ(expl.fluid_solves, expl.steps);
  // The fluid slows the fall below the free fall of the net weight.
  EXPECT_GT(strong.acceleration, 0.0);
  EXPECT_LT(strong.acceleration, strong.weight / strong.mass);
  // The explicit scheme lags the force by a step: the two agree to O(dt m_a / m).
  EXPECT_NEAR(expl.acceleration / strong.acceleration, 1.0, 0.05);
}

TEST(RigidBodyCoupling, StrongCouplingLiftsALightSphereByTheSameAddedMass) {
  const Release& heavy = heavy_strong();
  const double added_mass = heavy.weight / heavy.acceleration - heavy.mass;
  const Release light = release_sphere(0.3, CouplingScheme::strong);
  EXPECT_TRUE(light.converged);
  EXPECT_LE(light.max_change, 1e-4);
  const double expect = light.weight / (light.mass + added_mass);  // < 0: it rises
  EXPECT_NEAR(light.acceleration / expect, 1.0, 0.10)
      << light.acceleration << " vs " << expect << " (discrete added mass " << added_mass << ")";
  std::printf("discrete added mass %.4f = %.3f rho_f V; fluid solves per step: heavy %.2f, light %.2f\n", added_mass,
              added_mass / (light.mass / 0.3), double(heavy.fluid_solves) / heavy.steps,
              double(light.fluid_solves) / light.steps);
}

}  // namespace
}  // namespace hibmpm
