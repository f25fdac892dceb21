#include "ib/verification.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "ib/classification.hpp"
#include "ib/surface.hpp"

namespace hibmpm::verification {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

CouetteIbRun couette_ib_run(MPI_Comm comm, const CouetteIbSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double L = s.half_width, h = 2.0 * L / (s.n - 1), P = s.nz * h;
  const GridRecipe recipe = cartesian_grid({s.n, s.n, s.nz}, Vec3(-L, -L, 0.0), Vec3(L, L, P), {false, false, true});
  FluidParams p = steady_viscous_params(s.re, s.tol_residual_abs);
  p.multigrid_levels = s.multigrid_levels;
  const BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip);
  FlowCase c = make_flow_case(comm, recipe, p, b);

  // Bodies: they extend one period beyond the domain at both ends of the axis.
  const int segments = std::max(256, static_cast<int>(std::ceil(s.segments_per_h * 2.0 * std::numbers::pi * s.r2 / h)));
  const int layers = 6;
  std::vector<SurfaceMesh> bodies;
  bodies.push_back(cylinder_surface(s.r1, -P, 2.0 * P, segments, layers, 1));
  bodies.push_back(tube_surface(s.r2, 1.5 * std::sqrt(2.0) * L, -P, 2.0 * P, segments, layers));
  IbClassifier classifier(*c.grid);
  ClassifyOptions opt;
  opt.search_radius = 2.0 * h;
  const IbClassifier::Result cls = classifier.classify(bodies, c.solver->flags(), opt);
  c.solver->flags_changed();
  auto recon = std::make_shared<IbReconstruction>(*c.grid, c.solver->flags(), bodies, cls.ib_nodes);
  std::vector<RigidMotion> motion(2);
  motion[0].angular_velocity = Vec3(0, 0, s.omega);
  recon->set_kinematics(rigid_fields(motion));
  c.solver->set_immersed_boundary([recon](FlowState& q) { recon->apply(q); });

  CouetteSetup ex;
  ex.r1 = s.r1;
  ex.r2 = s.r2;
  ex.omega = s.omega;
  auto exact = [ex](const Vec3& x) {
    const double r = std::hypot(x[0], x[1]);
    if (r < ex.r1 || r > ex.r2) return std::array<double, 4>{0, 0, 0, 0};
    return couette_exact(ex, x);
  };
  set_initial(c, exact);  // exact start; the pseudo iterations converge to the discrete solution
  CouetteIbRun out;
  out.h = h;
  out.stats = recon->stats();
  out.wall_setup = seconds_since(t0);
  out.run.report = c.solver->solve_steady(s.max_iterations, 0.0);

  // Error over the fluid and IB nodes (the IB values are part of the discrete solution).
  const Grid& g = *c.grid;
  const FlowState& q = c.solver->state();
  const NodeFlags& fl = c.solver->flags();
  double loc[4] = {0, 0, 0, 0};  // max, sum V e^2, sum V, fluid count
  for_each(g.owned(), [&](int i, int j, int k) {
    const NodeKind kind = fl(i, j, k);
    if (kind != NodeKind::fluid && kind != NodeKind::ib) return;
    const std::array<double, 4> v = couette_exact(ex, g.x(i, j, k));
    double e2 = 0.0;
    for (int comp = 1; comp < 4; ++comp) {
      const double e = q[comp](i, j, k) - v[comp];
      loc[0] = std::max(loc[0], std::fabs(e));
      e2 += e * e;
    }
    const double vol = c.metrics->volume(i, j, k);
    loc[1] += vol * e2;
    loc[2] += vol;
    if (kind == NodeKind::fluid) loc[3] += 1.0;
  });
  double glob[3];
  MPI_Allreduce(&loc[0], &glob[0], 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(&loc[1], &glob[1], 2, MPI_DOUBLE, MPI_SUM, comm);
  double nf = 0.0;
  MPI_Allreduce(&loc[3], &nf, 1, MPI_DOUBLE, MPI_SUM, comm);
  out.run.error.max = glob[0];
  out.run.error.l2 = std::sqrt(glob[1] / glob[2]);
  out.fluid_nodes = static_cast<long long>(nf);

  // Torque on the inner cylinder over one period (side wall only): exact -4 pi B / Re per length.
  SurfaceMesh wall = cylinder_surface(s.r1, 0.0, P, segments, 2, 1);
  std::vector<Tri> side;
  for (const Tri& t : wall.triangles)
    if (std::fabs(triangle_normal(wall.vertices, t)[2]) < 1e-12) side.push_back(t);
  wall.triangles = side;
  const SurfaceTraction tr =
      surface_traction(g, fl, q, wall, 0, recon->kinematics(), s.re, Vec3::Zero());
  const double B = s.omega * s.r1 * s.r1 * s.r2 * s.r2 / (s.r2 * s.r2 - s.r1 * s.r1);
  out.torque = tr.torque[2] / P;
  out.torque_exact = -4.0 * std::numbers::pi * B / s.re;
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace hibmpm::verification
