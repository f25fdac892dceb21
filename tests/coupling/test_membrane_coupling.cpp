// Membranes in the flow (coupling/mpm_body_coupling.hpp): a Mooney-Rivlin sphere held at an
// equibiaxial stretch lambda in fluid at rest, inside and outside, in a closed box. Its elastic
// tension pulls inwards; the fluid inside cannot leave, so the membrane stays where it is and the
// interior pressure of the volume constraint must carry the Laplace jump 2 T(lambda) / r of the
// analytic inflation curve (the MPM issue's p(lambda), paper Section 5.1), while the fluid stays
// at rest. Every step goes through the whole loop: tractions of both sides, MPM, IB placement.
// Measured (25^3 nodes, d/h 12, 1280 triangles, 4 steps): the pressure 0.7 % above 2 T / r in
// both schemes, the volume to 1e-12, the radius to 7e-4, and currents of 0.7 % of T / mu (the
// discrete tractions of a faceted sphere are not exactly normal).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/mpm_body_coupling.hpp"
#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"
#include "solid/shape_measures.hpp"
#include "util/errors.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

struct Held {
  double pressure = 0.0, laplace = 0.0;  // interior pressure of the constraint and 2 T / r
  double volume_change = 0.0;            // |V / V0 - 1| at the end
  double radius_change = 0.0;            // largest |r_v / r - 1| over the vertices
  double speed = 0.0;                    // largest fluid speed over the capillary speed T / mu
};

constexpr int kNodes = 25;  // on [-1.2, 1.2]^3: d/h 12 for a sphere of radius 0.6

// The fluid of the membrane tests: Re 10, the cube's faces all of one kind.
vf::FlowCase membrane_box(BoundaryKind faces) {
  const int n = kNodes;
  const GridRecipe g = cartesian_grid({n, n, n}, Vec3(-1.2, -1.2, -1.2), Vec3(1.2, 1.2, 1.2), {false, false, false});
  FluidParams p = vf::lid_cavity_params(10.0);
  p.ib_volume_flux_correction = true;
  p.multigrid_levels = 3;
  p.beta = 400.0;
  p.max_pseudo_iterations = 400;
  return vf::make_flow_case(PETSC_COMM_WORLD, g, p, BoundaryConditions::all(g.layout.periodic, faces));
}

ImmersedBodiesOptions two_sided_options() {
  ImmersedBodiesOptions o;
  o.two_sided = true;
  o.search_radius = 2.0 * 2.4 / (kNodes - 1);
  return o;
}

Held hold_a_stretched_membrane(CouplingScheme scheme) {
  const double r = 0.6, lambda = 1.25, dt = 0.05;
  vf::FlowCase c = membrane_box(BoundaryKind::no_slip);
  const SurfaceMesh reference = icosphere(6, r / lambda);
  const MembraneMooneyRivlin law{1.0, 0.5, 0.02};
  MpmParams mp;
  mp.h = 0.1;
  MpmSolver membrane(reference, law, 0.5, MembraneModel::Triangles, mp);
  for (Vec3& x : membrane.points().x) x *= lambda;
  SurfaceMesh placed{membrane.points().x, reference.triangles};
  const ImmersedBodiesOptions o = two_sided_options();
  ImmersedBodies ib(*c.grid, {placed}, std::vector<PrescribedMotion>(1), o);
  CouplingOptions copt;
  copt.scheme = scheme;
  MpmBodyCoupling coupling(ib, {FreeMpmBody{0, membrane}}, copt);
  coupling.place_bodies();
  ib.update(*c.solver, 0.0);
  vf::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  for (int step = 0; step < 4; ++step) {
    const CouplingReport rep = coupling.step(*c.solver, dt);
    EXPECT_TRUE(rep.converged) << "step " << step;
  }
  Held h;
  h.pressure = coupling.volume_pressure(0);
  h.laplace = 2.0 * law.equibiaxial_tension(lambda) / r;
  const SurfaceMesh& now = ib.surfaces()[0];
  h.volume_change = std::abs(enclosed_volume(now.vertices, now.triangles) / coupling.body(0).volume - 1.0);
  for (const Vec3& x : now.vertices) h.radius_change = std::max(h.radius_change, std::abs(x.norm() / r - 1.0));
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const FlowState& q = c.solver->state();
    h.speed = std::max(h.speed, Vec3(q.u(i, j, k), q.v(i, j, k), q.w(i, j, k)).norm());
  });
  MPI_Allreduce(MPI_IN_PLACE, &h.speed, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  h.speed /= law.equibiaxial_tension(lambda) * c.solver->params().reynolds;
  return h;
}

TEST(MpmBodyCoupling, AStretchedMembraneHoldsTheLaplacePressureOfItsTension) {
  for (CouplingScheme scheme : {CouplingScheme::explicit_staggered, CouplingScheme::strong}) {
    const Held h = hold_a_stretched_membrane(scheme);
    std::printf("scheme %d: interior pressure %.6g, Laplace %.6g (%+.3f %%), volume %.2e, radius %.2e, speed %.2e\n",
                int(scheme), h.pressure, h.laplace, 100.0 * (h.pressure / h.laplace - 1.0), h.volume_change,
                h.radius_change, h.speed);
    EXPECT_NEAR(h.pressure / h.laplace, 1.0, 0.02);
    EXPECT_LT(h.volume_change, 1e-9);
    EXPECT_LT(h.radius_change, 0.01);
    EXPECT_LT(h.speed, 0.02);
  }
}

// The same sphere inflated through the fluid: the enclosed volume ramped to 1.15^3 V0, the fluid
// inside pumped in, the fluid outside leaving through open faces. At the end of the ramp the
// jump the membrane carries is the Laplace jump of its stretch, the volume is the target and the
// flow is a uniform dilation inside (div v = dV/dt / V, not zero) and a source flow outside.
// Measured (25^3 nodes, 1280 triangles, 20 steps, explicit): the jump 1.5 % above 2 T / r, the
// stretch to 1e-5, the radial speed at 1.3 R 0.61 of dr/dt (source flow: 0.59). A membrane as
// light as the fluid inside folds with the explicit scheme; strongly coupled with IQN-ILS
// (5.6 fluid solves a step) it ends 1.4 % below.
struct Inflated {
  double lambda = 0.0, jump = 0.0, laplace = 0.0;  // stretch reached, its jump, 2 T / r
  double volume_error = 0.0;                       // |V / V_target - 1|
  double outside = 0.0;                            // radial speed at 1.3-1.5 R over dr/dt
  int fluid_solves = 0, unconverged = 0;
};

constexpr double kR0 = 0.6, kStretch = 1.15, kDt = 0.05, kRamp = 1.0;

// The sphere inflated to kStretch over kRamp (20 steps) with membrane mass rho_s h0 = areal
// (in rho_f r0 units times r0) and coupling opt. Throws NumericalError if the membrane folds.
Inflated inflate_through_the_fluid(double areal, const CouplingOptions& opt) {
  vf::FlowCase c = membrane_box(BoundaryKind::outflow);
  const SurfaceMesh reference = icosphere(6, kR0);
  const MembraneMooneyRivlin law{1.0, 0.5, 0.02};
  MpmParams mp;
  mp.h = 0.1;
  // FLIP: PIC's transfers damp every point velocity a little each step, a drag of order
  // m (dr/dt) / dt on a moving membrane (here 1.4 times the Laplace jump at the default PIC).
  mp.flip = 0.99;
  MpmSolver membrane(reference, law, areal * kR0, MembraneModel::Triangles, mp);
  const ImmersedBodiesOptions o = two_sided_options();
  ImmersedBodies ib(*c.grid, {reference}, std::vector<PrescribedMotion>(1), o);
  MpmBodyCoupling coupling(ib, {FreeMpmBody{0, membrane, 0.0, kStretch, LoadRamp{kRamp}}}, opt);
  coupling.place_bodies();
  ib.update(*c.solver, 0.0);
  vf::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  Inflated f;
  const int steps = int(std::lround(kRamp / kDt));
  for (int step = 0; step < steps; ++step) {
    const CouplingReport rep = coupling.step(*c.solver, kDt);
    f.fluid_solves += rep.iterations;
    f.unconverged += !rep.converged;
  }
  const SurfaceMesh& now = ib.surfaces()[0];
  f.lambda = mean_vertex_radius(now.vertices) / mean_vertex_radius(reference.vertices);
  f.laplace = 2.0 * law.equibiaxial_tension(f.lambda) / (f.lambda * kR0);
  f.jump = coupling.pressure_jump(0);
  f.volume_error = std::abs(enclosed_volume(now.vertices, now.triangles) / coupling.body(0).target_volume(kRamp) - 1.0);
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const Vec3 x = c.grid->x(i, j, k);
    const double r = x.norm();
    if (r > 1.3 * f.lambda * kR0 && r < 1.5 * f.lambda * kR0) {
      const FlowState& q = c.solver->state();
      f.outside = std::max(f.outside, Vec3(q.u(i, j, k), q.v(i, j, k), q.w(i, j, k)).dot(x / r));
    }
  });
  MPI_Allreduce(MPI_IN_PLACE, &f.outside, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  f.outside /= (kStretch - 1.0) * kR0 / kRamp;
  std::printf("stretch %.5f, jump %.6g, Laplace %.6g (%+.2f %%), outside speed %.3f of dr/dt, %d fluid solves, "
              "%d unconverged steps\n",
              f.lambda, f.jump, f.laplace, 100.0 * (f.jump / f.laplace - 1.0), f.outside, f.fluid_solves,
              f.unconverged);
  return f;
}

TEST(MpmBodyCoupling, AMembraneInflatedThroughTheFluidCarriesTheLaplaceJumpOfItsStretch) {
  CouplingOptions opt;
  opt.scheme = CouplingScheme::explicit_staggered;
  // rho_s h0 = 40 rho_f r0: the explicit scheme's stable side (docs/fsi.md, "Membranes").
  const Inflated f = inflate_through_the_fluid(40.0, opt);
  EXPECT_LT(f.volume_error, 1e-9);
  EXPECT_NEAR(f.lambda, kStretch, 2e-3);
  EXPECT_NEAR(f.jump / f.laplace, 1.0, 0.05);  // measured +1.5 %: the membrane rings from the start of the ramp
  // A source flow u = R^2 R' / r^2 outside: at r = 1.3 R it is 0.59 R'; at rest it would be 0.
  EXPECT_GT(f.outside, 0.4);
  EXPECT_LT(f.outside, 0.8);
}

// A membrane as light as the fluid it encloses (rho_s h0 = rho_f r0): the explicit scheme
// folds it, the strong one with IQN-ILS inflates it.
TEST(MpmBodyCoupling, TheStrongSchemeWithQuasiNewtonInflatesAMembraneTheExplicitOneFolds) {
  CouplingOptions explicit_opt;
  explicit_opt.scheme = CouplingScheme::explicit_staggered;
  EXPECT_THROW(inflate_through_the_fluid(1.0, explicit_opt), NumericalError);
  CouplingOptions opt;
  opt.scheme = CouplingScheme::strong;
  opt.quasi_newton = true;
  opt.tolerance = 3e-3;
  const Inflated f = inflate_through_the_fluid(1.0, opt);
  EXPECT_EQ(f.unconverged, 0);
  EXPECT_LT(f.volume_error, 1e-9);
  EXPECT_NEAR(f.lambda, kStretch, 2e-3);
  EXPECT_NEAR(f.jump / f.laplace, 1.0, 0.05);
}

}  // namespace
}  // namespace hibmpm
