// Deforming immersed bodies (ImmersedBodies::drive with vertex motion, NUMERICS §2.6): a closed
// material surface carried by simple shear u = gamma y e_x between moving walls. The surface
// shears into an inclined ellipsoid while the flow stays the simple shear exactly (every
// operator of the scheme is exact for a linear field), so the fluid error measures how the
// vertex velocities reach the IB nodes, and the surface tractions have a closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/verification.hpp"
#include "grid/generators.hpp"
#include "grid/petsc.hpp"
#include "ib/immersed_bodies.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

struct ShearedSurface {
  double flow_error = 0.0;      // max |u - gamma y e_x| over the fluid and IB nodes, / (gamma H)
  double traction_error = 0.0;  // max |t - t_exact| over the triangles, / (mu gamma)
  long long located = 0, located_inside = 0;
  long long side_changes = 0;  // nodes whose region changed over the run (two-sided)
  double strain = 0.0;         // gamma t at the end
};

ShearedSurface shear_a_material_surface(bool two_sided) {
  const int n = 21;
  const double gamma = 1.0, H = 1.0, re = 1.0, dt = 0.15;
  const GridRecipe r = cartesian_grid({n - 1, n, n - 1}, Vec3(-1, -H, -1), Vec3(1, H, 1), {true, false, true});
  FluidParams p = vf::lid_cavity_params(re);
  p.ib_volume_flux_correction = true;
  p.max_pseudo_iterations = 400;
  p.tol_residual_rel = 1e-8;
  p.tol_residual_abs = 1e-10;
  p.tol_divergence = 1e-9;
  p.tol_update = 1e-11;
  BoundaryConditions b = BoundaryConditions::all(r.layout.periodic, BoundaryKind::periodic);
  b[Face::j_lo].kind = b[Face::j_hi].kind = BoundaryKind::moving_wall;
  b[Face::j_lo].velocity = Vec3(-gamma * H, 0, 0);
  b[Face::j_hi].velocity = Vec3(gamma * H, 0, 0);
  vf::FlowCase c = vf::make_flow_case(PETSC_COMM_WORLD, r, p, b);
  const double h = 2.0 / (n - 1);
  const SurfaceMesh rest = icosphere(8, 0.42, Vec3(0.013, -0.021, 0.007));
  ImmersedBodiesOptions o;
  o.search_radius = 2.0 * h;
  o.two_sided = two_sided;
  ImmersedBodies ib(*c.grid, {rest}, std::vector<PrescribedMotion>(1), o);
  auto shear = [&](const Vec3& x) { return Vec3(gamma * x[1], 0, 0); };
  auto place = [&](double t) {
    SurfaceMesh s = rest;
    VertexMotion m;
    for (Vec3& x : s.vertices) {
      m.velocity.push_back(shear(x));  // y does not change: the exact path x0 + gamma y0 t e_x
      m.acceleration.push_back(Vec3::Zero());
      x += t * shear(x);
    }
    ib.drive(0, s, m);
    ib.update(*c.solver, t);
    return s;
  };
  place(0.0);
  vf::set_initial(c, [&](const Vec3& x) {
    const Vec3 u = shear(x);
    return std::array<double, 4>{0.0, u[0], u[1], u[2]};
  });
  std::vector<int> region0(c.grid->local_size(), 0);
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    region0[c.grid->offset(i, j, k)] = c.solver->flags().region(c.grid->offset(i, j, k));
  });
  ShearedSurface out;
  const int steps = 6;
  SurfaceMesh s;
  for (int step = 1; step <= steps; ++step) {
    s = place(step * dt);
    const StepReport rep = c.solver->step(dt);
    EXPECT_TRUE(rep.converged) << "step " << step << " residual " << rep.residual;
  }
  out.strain = gamma * steps * dt;
  const NodeFlags& f = c.solver->flags();
  const FlowState& q = c.solver->state();
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    const std::ptrdiff_t o = c.grid->offset(i, j, k);
    out.side_changes += f.region(o) != region0[o];
    if (f(i, j, k) != NodeKind::fluid && f(i, j, k) != NodeKind::ib) return;
    const Vec3 u(q.u(i, j, k), q.v(i, j, k), q.w(i, j, k));
    out.flow_error = std::max(out.flow_error, (u - shear(c.grid->x(i, j, k))).norm() / (gamma * H));
  });
  MPI_Allreduce(MPI_IN_PLACE, &out.flow_error, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &out.side_changes, 1, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  const SurfaceTraction t = ib.traction(*c.solver, 0);
  out.located = t.located;
  out.located_inside = t.located_inside;
  for (std::size_t m = 0; m < s.triangles.size(); ++m) {
    // sigma n with sigma = mu gamma (e_x e_y + e_y e_x); the membrane load (both sides) is zero
    const Vec3 nrm = triangle_normal(s.vertices, s.triangles[m]);
    const Vec3 exact = two_sided ? Vec3(Vec3::Zero()) : Vec3(Vec3(gamma * nrm[1], gamma * nrm[0], 0.0) / re);
    out.traction_error = std::max(out.traction_error, (t.traction[m] - exact).norm() * re / gamma);
  }
  return out;
}

// Measured (21 x 21 x 21 nodes, sphere d/h 8.4, strain 0.9): flow and traction errors at
// round-off (6e-16 and 5e-15, both variants, 1 and 2 ranks). Given the rigid motion of its
// centroid instead of its vertex velocities, the same surface leaves a flow error of 0.4 and a
// traction error of 2.8. At strain 1.2 the inner side of the tips is too thin for d/h 8.4: an
// inner IB node finds no host cell of its own side (ReconstructionStats::no_stencil).
TEST(DeformingBody, AMaterialMembraneInShearLeavesTheShearFlowUntouched) {
  const ShearedSurface r = shear_a_material_surface(true);
  EXPECT_LT(r.flow_error, 1e-12);
  EXPECT_LT(r.traction_error, 1e-12);
  EXPECT_EQ(r.located, 1280);
  EXPECT_EQ(r.located_inside, 1280);
  EXPECT_GT(r.side_changes, 100);  // the surface really moved through the grid
}

TEST(DeformingBody, AShearedSolidBodyFeelsTheShearStress) {
  const ShearedSurface r = shear_a_material_surface(false);
  EXPECT_LT(r.flow_error, 1e-12);
  EXPECT_LT(r.traction_error, 1e-12);
  EXPECT_EQ(r.located, 1280);
}

}  // namespace
}  // namespace hibmpm
