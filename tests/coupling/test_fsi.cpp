// FSI coupling of rigid bodies (coupling/fsi.hpp): Aitken's relaxation on a fixed point the
// plain iteration cannot solve, and spheres released from rest in a closed box of fluid. Their
// first motion is set by the added mass: (m + m_a) A = (m - rho_f V) g. The discrete m_a of an
// IB sphere at d/h = 8 is 1.34 rho_f V, well above the potential-flow 0.56 with these walls (the
// no-slip reconstruction drags a layer of about one cell along; docs/fsi.md), so the tests
// measure it on a heavy sphere and check that a light one, which only the strongly coupled
// scheme can follow, obeys the same balance. The same sphere as a stiff volumetric MPM solid
// (coupling/mpm_body_coupling.hpp) must fall as the rigid one, heavy and nearly neutrally buoyant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "coupling/fsi.hpp"
#include "coupling/mpm_body_coupling.hpp"
#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"
#include "solid/shape_measures.hpp"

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

// A rigid body's coupled steps solve nearly the same fixed point every step, x = a_n - J x with
// the added mass in J: started from the last step's factor (coupling.reuse_relaxation), Aitken
// needs one relaxed update a step, where restarting from omega_0 needs a second.
TEST(AitkenRelaxation, ReusingTheLastStepsFactorSavesAnUpdateOnTheNextStep) {
  const double J = 1.7;  // the lagged-force map diverges: |J| > 1
  auto solve = [&](AitkenRelaxation& aitken, bool keep, double a) {
    aitken.restart(keep);
    double x = 0.0;
    int evaluations = 0;
    for (; evaluations < 50; ++evaluations) {
      const double r = a - J * x - x;
      if (std::fabs(r) < 1e-10 * std::fabs(a)) break;
      x += aitken.factor({r}) * r;
    }
    EXPECT_NEAR(x, a / (1.0 + J), 1e-9 * std::fabs(a));
    return evaluations + 1;  // the last evaluation confirms convergence
  };
  AitkenRelaxation fresh(0.5), reused(0.5);
  for (int step = 0; step < 4; ++step) {
    const double a = 1.0 + 0.1 * step;
    const int restarted = solve(fresh, false, a), kept = solve(reused, true, a);
    EXPECT_EQ(restarted, 3) << "step " << step;  // omega_0, then Aitken's exact factor, then the check
    EXPECT_EQ(kept, step == 0 ? 3 : 2) << "step " << step;
  }
  EXPECT_NEAR(reused.carried(), 1.0 / (1.0 + J), 1e-12);
  // A factor that is no relaxation (here negative) is not carried over.
  AitkenRelaxation odd(0.5);
  odd.set_carried(-0.3);
  odd.restart(true);
  EXPECT_EQ(odd.current(), 0.5);
}

// Once the residuals are down to the evaluations' own noise (an inexact fluid solve), Aitken's
// later factors scatter; the factor carried to the next step is the first one, the slope of
// the map from the two largest residuals.
TEST(AitkenRelaxation, TheCarriedFactorIsTheFirstOneNotTheLastNoisyOne) {
  const double J = 1.7, a = 1.0, noise = 1e-4;
  AitkenRelaxation aitken(0.5);
  aitken.restart(true);
  double x = 0.0, first = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double eta = k < 2 ? 0.0 : noise * (k % 2 ? 1.0 : -0.2);  // exact until the first update
    const double r = a - J * x - x + eta;
    const double w = aitken.factor({r});
    if (k == 1) first = w;
    x += w * r;
  }
  EXPECT_NEAR(first, 1.0 / (1.0 + J), 1e-12);
  EXPECT_EQ(aitken.carried(), first);
  EXPECT_GT(std::fabs(aitken.current() - first), 0.05);  // the last factor scattered
  aitken.restart(true);
  EXPECT_EQ(aitken.current(), first);
}

struct Release {
  double acceleration = 0.0;        // mean dV_z/dt over the run
  double weight = 0.0, mass = 0.0;  // net weight (m - rho_f V) |g| and m
  double max_change = 0.0;          // largest interface change at the end of a step
  int fluid_solves = 0, steps = 0, pseudo_iterations = 0;
  int fewest_solves = std::numeric_limits<int>::max();  // of any step
  bool converged = true;
};

// Sphere of radius 0.5 at rest in the middle of the box [-1.5, 1.5]^3 (no-slip walls, 25^3
// nodes, d/h = 8), gravity -z, Re = 100 on the radius-free units, released at t = 0 and followed
// for 6 steps of 0.02. No momentum dissipation: the cell Reynolds number stays below 1.
constexpr int kNodes = 25, kSteps = 6;
constexpr double kDt = 0.02;

struct ReleaseBox {
  verification::FlowCase c;
  SurfaceMesh sphere = icosphere(8, 0.5);
  std::unique_ptr<ImmersedBodies> ib{};
};

ReleaseBox release_box() {
  const int n = kNodes;
  const GridRecipe r =
      cartesian_grid({n - 1, n - 1, n - 1}, Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5), {false, false, false});
  FluidParams p = verification::lid_cavity_params(100.0);
  p.eps4_momentum = 0.0;
  p.multigrid_levels = 3;
  p.beta = std::pow(1.5 / kDt, 2);
  p.tol_residual_abs = 0.0;
  p.tol_residual_rel = 1e-4;
  p.tol_divergence = 1e-6;
  p.tol_update = 1e-8;
  p.ib_volume_flux_correction = true;
  ReleaseBox box{verification::make_flow_case(PETSC_COMM_WORLD, r, p,
                                              BoundaryConditions::all(r.layout.periodic, BoundaryKind::no_slip))};
  ImmersedBodiesOptions opt;
  opt.search_radius = 2.0 * 3.0 / (n - 1);
  opt.reconstruction.profile = ReconstructionOptions::Profile::quadratic;
  opt.reconstruction.require_all_fluid = false;
  box.ib = std::make_unique<ImmersedBodies>(*box.c.grid, std::vector<SurfaceMesh>{box.sphere},
                                            std::vector<PrescribedMotion>(1), opt);
  return box;
}

// Places the coupled body, starts the fluid at rest and runs the steps.
template <class Coupling>
void release(ReleaseBox& box, Coupling& fsi, Release& out) {
  fsi.place_bodies();
  box.ib->update(*box.c.solver, 0.0);
  verification::set_initial(box.c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  out.steps = kSteps;
  for (int s = 1; s <= out.steps; ++s) {
    const CouplingReport rep = fsi.step(*box.c.solver, kDt);
    out.fluid_solves += rep.iterations;
    out.fewest_solves = std::min(out.fewest_solves, rep.iterations);
    out.pseudo_iterations += rep.pseudo_iterations;
    out.converged = out.converged && rep.converged;
    out.max_change = std::max(out.max_change, rep.interface_change);
  }
}

CouplingOptions coupling_options(CouplingScheme scheme, double first_solve_tolerance_factor = 1.0) {
  CouplingOptions copt;
  copt.scheme = scheme;
  copt.tolerance = 1e-4;
  copt.first_solve_tolerance_factor = first_solve_tolerance_factor;
  return copt;
}

Release release_sphere(double density_ratio, CouplingScheme scheme, double first_solve_tolerance_factor = 1.0) {
  ReleaseBox box = release_box();
  const double volume = enclosed_volume(box.sphere.vertices, box.sphere.triangles);
  FreeRigidBody body{0, RigidBody(box.sphere, solid_mass_properties(box.sphere, density_ratio)), volume, 0.5};
  RigidBodyCoupling fsi(*box.ib, {body}, Vec3(0, 0, -1), coupling_options(scheme, first_solve_tolerance_factor));
  Release out;
  release(box, fsi, out);
  out.mass = fsi.body(0).body.mass();
  out.weight = (out.mass - volume) * 1.0;
  out.acceleration = -fsi.body(0).body.velocity()[2] / (out.steps * kDt);
  return out;
}

// The same sphere as a volumetric MPM solid (coupling/mpm_body_coupling.hpp): points at half of
// its background cell h = 0.1, the surface vertices as surface points, neo-Hookean of shear
// modulus mu0 and bulk modulus 10 mu0, its net weight a body force.
Release release_mpm_sphere(double density_ratio, double mu0, CouplingScheme scheme, double* aspect = nullptr) {
  ReleaseBox box = release_box();
  MpmParams prm;
  prm.h = 0.1;
  prm.gravity = net_gravity(Vec3(0, 0, -1), density_ratio);
  MaterialPoints pts = fill_volume(box.sphere, 0.05, density_ratio);
  const std::size_t first = add_surface_points(pts, box.sphere, 0.025);
  FreeMpmBody body{0,
                   MpmSolver(pts, NeoHookean{0.5 * mu0, 10.0 * mu0}, density_ratio, prm),
                   0.0,
                   1.0,
                   LoadRamp{},
                   first,
                   box.sphere.triangles};
  MpmBodyCoupling fsi(*box.ib, {body}, coupling_options(scheme));
  Release out;
  release(box, fsi, out);
  const MaterialPoints& p = fsi.body(0).solid.points();
  out.mass = total_mass(p);
  out.weight = out.mass * (1.0 - 1.0 / density_ratio);
  out.acceleration = -linear_momentum(p)[2] / out.mass / (out.steps * kDt);
  if (aspect) *aspect = shape_measures(fsi.body(0).surface()).aspect_ratio();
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

// CouplingOptions::first_solve_tolerance_factor: the first solve of a step stops early, and the
// later ones carry its iterate to the full per-step tests, so no step ends on the loosened solve
// and the fall is the one of the full tests to the coupling tolerance.
TEST(RigidBodyCoupling, ALoosenedFirstSolveNeverEndsAStepAndKeepsTheFall) {
  const Release& tight = heavy_strong();
  const Release loose = release_sphere(8.0, CouplingScheme::strong, 5.0);
  EXPECT_TRUE(loose.converged);
  EXPECT_LE(loose.max_change, 1e-4);
  EXPECT_EQ(tight.fewest_solves, 1);  // with the full tests some step ends on its first solve
  EXPECT_GE(loose.fewest_solves, 2);
  EXPECT_NEAR(loose.acceleration / tight.acceleration, 1.0, 1e-4);
  std::printf(
      "pseudo iterations over %d steps: %d with the full tests (%d fluid solves), %d loosened (%d); acceleration "
      "%+.1e of the full tests'; fewest solves in a step %d and %d\n",
      tight.steps, tight.pseudo_iterations, tight.fluid_solves, loose.pseudo_iterations, loose.fluid_solves,
      loose.acceleration / tight.acceleration - 1.0, tight.fewest_solves, loose.fewest_solves);
}

// A checkpoint keeps the bodies' states, the last wrench, the wrench before it (for the
// predictor) and the carried Aitken factor; the last two came in later versions, and a
// checkpoint without them still resumes: the states and the last wrench restored, the factor
// left at its default. Any other length is refused.
TEST(RigidBodyCoupling, ResumesCheckpointsWrittenBeforeThePredictorAndTheCarriedFactor) {
  ReleaseBox box = release_box();
  const double volume = enclosed_volume(box.sphere.vertices, box.sphere.triangles);
  const FreeRigidBody body{0, RigidBody(box.sphere, solid_mass_properties(box.sphere, 8.0)), volume, 0.5};
  CouplingOptions copt = coupling_options(CouplingScheme::strong);
  copt.reuse_relaxation = true;
  RigidBodyCoupling fsi(*box.ib, {body}, Vec3(0, 0, -1), copt);
  fsi.place_bodies();
  box.ib->update(*box.c.solver, 0.0);
  verification::set_initial(box.c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  for (int s = 0; s < 2; ++s) fsi.step(*box.c.solver, kDt);
  const std::vector<double> saved = fsi.save();
  ASSERT_EQ(saved.size(), 14u + 12u + 1u);
  ASSERT_NE(saved.back(), copt.initial_relaxation);  // the carried factor

  const auto resumed = [&](std::size_t length, bool& ok) {
    auto copy = std::make_unique<RigidBodyCoupling>(*box.ib, std::vector<FreeRigidBody>{body}, Vec3(0, 0, -1), copt);
    ok = copy->restore(std::vector<double>(saved.begin(), saved.begin() + std::ptrdiff_t(length)));
    return copy;
  };
  bool ok = false;
  for (const std::size_t length : {saved.size(), saved.size() - 1, std::size_t(14 + 6)}) {
    const std::vector<double> again = resumed(length, ok)->save();
    ASSERT_TRUE(ok) << length;
    // What the checkpoint held comes back; a missing factor is the default one.
    std::vector<double> expect(saved.begin(), saved.begin() + std::ptrdiff_t(std::min(length, saved.size() - 1)));
    expect.push_back(length == saved.size() ? saved.back() : copt.initial_relaxation);
    EXPECT_EQ(again, expect) << length;
  }
  for (const std::size_t length : {std::size_t(14 + 5), std::size_t(14 + 8), std::size_t(14)}) {
    resumed(length, ok);
    EXPECT_FALSE(ok) << length;
  }
}

// A stiff MPM sphere (mu0 = 2000 rho_f U^2: its strain under the net weight about 1e-4) falls
// like the rigid sphere of the same density: the vertex loads of the momentum balance carry the
// same force, distributed over the surface points, and the solid's grid carries it to its mass
// (measured: accelerations 0.015 % apart, 3.7 fluid solves per step).
TEST(MpmBodyCoupling, AStiffMpmSphereFallsLikeTheRigidOne) {
  const Release& rigid = heavy_strong();
  double aspect = 0.0;
  const Release mpm = release_mpm_sphere(8.0, 2000.0, CouplingScheme::strong, &aspect);
  EXPECT_TRUE(mpm.converged);
  EXPECT_LE(mpm.max_change, 1e-4);
  EXPECT_NEAR(mpm.mass / rigid.mass, 1.0, 0.01);
  EXPECT_NEAR(mpm.acceleration / rigid.acceleration, 1.0, 0.005)
      << mpm.acceleration << " vs rigid " << rigid.acceleration;
  EXPECT_LT(aspect - 1.0, 1e-3);
  std::printf("MPM sphere: acceleration %.5f (rigid %.5f), aspect ratio %.6f, fluid solves per step %.2f\n",
              mpm.acceleration, rigid.acceleration, aspect, double(mpm.fluid_solves) / mpm.steps);
}

// Near neutral buoyancy (the ten Cate and soft spheres' 1.17 rho_f): the discrete added mass
// exceeds the body's, so only the strong scheme can follow; on the vertex loads of the MPM body
// it converges to the rigid sphere's fall (measured: 0.13 % apart, 6 fluid solves per step
// against the rigid wrench's 2.5).
TEST(MpmBodyCoupling, ANearlyNeutrallyBuoyantStiffSphereFollowsTheRigidOneWithStrongCoupling) {
  const Release rigid = release_sphere(1.17, CouplingScheme::strong);
  const Release mpm = release_mpm_sphere(1.17, 2000.0, CouplingScheme::strong);
  EXPECT_TRUE(rigid.converged);
  EXPECT_TRUE(mpm.converged);
  EXPECT_LE(mpm.max_change, 1e-4);
  EXPECT_NEAR(mpm.acceleration / rigid.acceleration, 1.0, 0.005)
      << mpm.acceleration << " vs rigid " << rigid.acceleration;
  std::printf("rho_s / rho_f 1.17: MPM %.5f, rigid %.5f; fluid solves per step %.2f (rigid %.2f)\n", mpm.acceleration,
              rigid.acceleration, double(mpm.fluid_solves) / mpm.steps, double(rigid.fluid_solves) / rigid.steps);
}

}  // namespace
}  // namespace hibmpm
