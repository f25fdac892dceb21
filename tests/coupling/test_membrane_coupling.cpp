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

}  // namespace
}  // namespace hibmpm
