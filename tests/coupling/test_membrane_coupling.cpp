// Membranes in the flow (coupling/membrane_coupling.hpp): a Mooney-Rivlin sphere held at an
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

#include "coupling/membrane_coupling.hpp"
#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"
#include "solid/shape_measures.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

struct Held {
  double pressure = 0.0, laplace = 0.0;  // interior pressure of the constraint and 2 T / r
  double volume_change = 0.0;            // |V / V0 - 1| at the end
  double radius_change = 0.0;            // largest |r_v / r - 1| over the vertices
  double speed = 0.0;                    // largest fluid speed over the capillary speed T / mu
};

Held hold_a_stretched_membrane(CouplingScheme scheme) {
  const int n = 25;
  const double r = 0.6, lambda = 1.25, dt = 0.05;
  const GridRecipe g = cartesian_grid({n, n, n}, Vec3(-1.2, -1.2, -1.2), Vec3(1.2, 1.2, 1.2), {false, false, false});
  FluidParams p = vf::lid_cavity_params(10.0);
  p.ib_volume_flux_correction = true;
  p.multigrid_levels = 3;
  p.beta = 400.0;
  p.max_pseudo_iterations = 400;
  vf::FlowCase c =
      vf::make_flow_case(PETSC_COMM_WORLD, g, p, BoundaryConditions::all(g.layout.periodic, BoundaryKind::no_slip));
  const SurfaceMesh reference = icosphere(6, r / lambda);
  const MembraneMooneyRivlin law{1.0, 0.5, 0.02};
  MpmParams mp;
  mp.h = 0.1;
  MpmSolver membrane(reference, law, 0.5, MembraneModel::Triangles, mp);
  for (Vec3& x : membrane.points().x) x *= lambda;
  SurfaceMesh placed{membrane.points().x, reference.triangles};
  ImmersedBodiesOptions o;
  o.two_sided = true;
  o.search_radius = 2.0 * 2.4 / (n - 1);
  ImmersedBodies ib(*c.grid, {placed}, std::vector<PrescribedMotion>(1), o);
  CouplingOptions copt;
  copt.scheme = scheme;
  MembraneCoupling coupling(ib, {FreeMembrane{0, membrane, 0.0}}, copt);
  coupling.place_membranes();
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
  h.volume_change = std::abs(enclosed_volume(now.vertices, now.triangles) / coupling.membrane(0).volume - 1.0);
  for (const Vec3& x : now.vertices) h.radius_change = std::max(h.radius_change, std::abs(x.norm() / r - 1.0));
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const FlowState& q = c.solver->state();
    h.speed = std::max(h.speed, Vec3(q.u(i, j, k), q.v(i, j, k), q.w(i, j, k)).norm());
  });
  MPI_Allreduce(MPI_IN_PLACE, &h.speed, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  h.speed /= law.equibiaxial_tension(lambda) * p.reynolds;
  return h;
}

TEST(MembraneCoupling, AStretchedMembraneHoldsTheLaplacePressureOfItsTension) {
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
// Measured (25^3 nodes, 1280 triangles, 20 steps): the jump 2.5 % below 2 T / r, the stretch
// to 1e-5, the radial speed at 1.3 R 0.61 of dr/dt (source flow: 0.59).
TEST(MembraneCoupling, AMembraneInflatedThroughTheFluidCarriesTheLaplaceJumpOfItsStretch) {
  const int n = 25;
  const double r0 = 0.6, stretch = 1.15, dt = 0.05, ramp = 1.0;
  const GridRecipe g = cartesian_grid({n, n, n}, Vec3(-1.2, -1.2, -1.2), Vec3(1.2, 1.2, 1.2), {false, false, false});
  FluidParams p = vf::lid_cavity_params(10.0);
  p.ib_volume_flux_correction = true;
  p.multigrid_levels = 3;
  p.beta = 400.0;
  p.max_pseudo_iterations = 400;
  vf::FlowCase c =
      vf::make_flow_case(PETSC_COMM_WORLD, g, p, BoundaryConditions::all(g.layout.periodic, BoundaryKind::outflow));
  const SurfaceMesh reference = icosphere(6, r0);
  const MembraneMooneyRivlin law{1.0, 0.5, 0.02};
  MpmParams mp;
  mp.h = 0.1;
  // FLIP: PIC's transfers damp every point velocity a little each step, a drag of order
  // m (dr/dt) / dt on a moving membrane (here 1.4 times the Laplace jump at the default PIC).
  mp.flip = 0.99;
  // rho_s h0 = 40 rho_f r0: the explicit scheme's stable side (docs/fsi.md, "Membranes").
  MpmSolver membrane(reference, law, 40.0 * r0, MembraneModel::Triangles, mp);
  ImmersedBodiesOptions o;
  o.two_sided = true;
  o.search_radius = 2.0 * 2.4 / (n - 1);
  ImmersedBodies ib(*c.grid, {reference}, std::vector<PrescribedMotion>(1), o);
  MembraneCoupling coupling(ib, {FreeMembrane{0, membrane, 0.0, stretch, ramp}}, CouplingOptions{});
  coupling.place_membranes();
  ib.update(*c.solver, 0.0);
  vf::set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  const int steps = int(std::lround(ramp / dt));
  for (int step = 0; step < steps; ++step) {
    const CouplingReport rep = coupling.step(*c.solver, dt);
    ASSERT_TRUE(rep.converged) << "step " << step;
  }
  const SurfaceMesh& now = ib.surfaces()[0];
  const FreeMembrane& m = coupling.membrane(0);
  const double lambda = mean_vertex_radius(now.vertices) / mean_vertex_radius(reference.vertices);
  const double laplace = 2.0 * law.equibiaxial_tension(lambda) / (lambda * r0);
  const double jump = coupling.pressure_jump(0);
  double out = 0.0;  // radial speed just outside over dr/dt
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const Vec3 x = c.grid->x(i, j, k);
    const double r = x.norm();
    if (r > 1.3 * lambda * r0 && r < 1.5 * lambda * r0) {
      const FlowState& q = c.solver->state();
      out = std::max(out, Vec3(q.u(i, j, k), q.v(i, j, k), q.w(i, j, k)).dot(x / r));
    }
  });
  MPI_Allreduce(MPI_IN_PLACE, &out, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  const double rate = (stretch - 1.0) * r0 / ramp;
  std::printf("stretch %.5f (target %.5f), jump %.6g, Laplace %.6g (%+.2f %%), outside speed %.3f of dr/dt\n", lambda,
              stretch, jump, laplace, 100.0 * (jump / laplace - 1.0), out / rate);
  EXPECT_NEAR(enclosed_volume(now.vertices, now.triangles) / m.target_volume(ramp), 1.0, 1e-9);
  EXPECT_NEAR(lambda, stretch, 2e-3);
  EXPECT_NEAR(jump / laplace, 1.0, 0.05);  // measured -2.5 %: the membrane rings from the start of the ramp
  // A source flow u = R^2 R' / r^2 outside: at r = 1.3 R it is 0.59 R'; at rest it would be 0.
  EXPECT_GT(out / rate, 0.4);
  EXPECT_LT(out / rate, 0.8);
}

}  // namespace
}  // namespace hibmpm
