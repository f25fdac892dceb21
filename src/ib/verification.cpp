#include "ib/verification.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "ib/classification.hpp"
#include "ib/immersed_bodies.hpp"
#include "ib/surface.hpp"

namespace hibmpm::verification {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// x component of the pressure force -sum p n_x dS over the triangles of a traction result.
double pressure_force_x(const SurfaceMesh& m, const SurfaceTraction& tr) {
  double f = 0.0;
  for (std::size_t e = 0; e < m.triangles.size(); ++e)
    f -= tr.pressure[e] * triangle_normal(m.vertices, m.triangles[e])[0] * triangle_area(m.vertices, m.triangles[e]);
  return f;
}
// Icosphere frequency whose mean edge is about edge_over_h * h on the unit-diameter sphere.
int sphere_frequency(double h, double edge_over_h) {
  return std::max(4, static_cast<int>(std::ceil(0.6 / (edge_over_h * h))));
}
ImmersedBodiesOptions ib_options(double search_radius, const ReconstructionOptions& r = {}) {
  ImmersedBodiesOptions o;
  o.reconstruction = r;
  o.search_radius = search_radius;
  return o;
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
  std::vector<PrescribedMotion> motion(2);
  motion[0].angular_velocity = Vec3(0, 0, s.omega);
  ImmersedBodiesOptions io = ib_options(2.0 * h);
  io.two_sided = s.two_sided;
  ImmersedBodies ib(*c.grid, bodies, motion, io);
  ib.update(*c.solver, 0.0);

  CouetteSetup ex;
  ex.r1 = s.r1;
  ex.r2 = s.r2;
  ex.omega = s.omega;
  // Rigid rotation inside the inner cylinder, Couette between the cylinders, rest outside.
  auto exact = [ex](const Vec3& x) {
    const double r = std::hypot(x[0], x[1]);
    if (r < ex.r1) return std::array<double, 4>{0, -ex.omega * x[1], ex.omega * x[0], 0};
    if (r > ex.r2) return std::array<double, 4>{0, 0, 0, 0};
    return couette_exact(ex, x);
  };
  set_initial(c, exact);  // exact start; the pseudo iterations converge to the discrete solution
  CouetteIbRun out;
  out.h = h;
  out.stats = ib.stats().reconstruction;
  out.wall_setup = seconds_since(t0);
  out.run.report = c.solver->solve_steady(s.max_iterations, 0.0);

  // Errors over the fluid and IB nodes of each region (the IB values are part of the discrete
  // solution): 0 between the cylinders, 1 inside the inner one, 2 outside the tube (two-sided).
  const Grid& g = *c.grid;
  const FlowState& q = c.solver->state();
  const NodeFlags& fl = c.solver->flags();
  std::array<double, 3> emax{0, 0, 0}, esum{0, 0, 0}, vsum{0, 0, 0};
  double fluid = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    const NodeKind kind = fl(i, j, k);
    if (kind != NodeKind::fluid && kind != NodeKind::ib) return;
    const auto o = g.offset(i, j, k);
    const int region = std::min<int>(fl.region(o), 2);
    const std::array<double, 4> v = exact(g.x(i, j, k));
    double e2 = 0.0;
    for (int comp = 1; comp < 4; ++comp) {
      const double e = q[comp](i, j, k) - v[comp];
      emax[region] = std::max(emax[region], std::fabs(e));
      e2 += e * e;
    }
    const double vol = c.metrics->volume(i, j, k);
    esum[region] += vol * e2;
    vsum[region] += vol;
    if (kind == NodeKind::fluid && region == 0) fluid += 1.0;
  });
  MPI_Allreduce(MPI_IN_PLACE, emax.data(), 3, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(MPI_IN_PLACE, esum.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, vsum.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(MPI_IN_PLACE, &fluid, 1, MPI_DOUBLE, MPI_SUM, comm);
  ErrorNorms* norms[3] = {&out.run.error, &out.core, &out.corners};
  for (int r = 0; r < 3; ++r) {
    norms[r]->max = emax[r];
    norms[r]->l2 = vsum[r] > 0.0 ? std::sqrt(esum[r] / vsum[r]) : 0.0;
  }
  out.fluid_nodes = static_cast<long long>(fluid);

  // Torque on the inner cylinder over one period (side wall only): exact -4 pi B / Re per length.
  SurfaceMesh wall = cylinder_surface(s.r1, 0.0, P, segments, 2, 1);
  std::vector<Tri> side;
  for (const Tri& t : wall.triangles)
    if (std::fabs(triangle_normal(wall.vertices, t)[2]) < 1e-12) side.push_back(t);
  wall.triangles = side;
  const SurfaceTraction tr =
      surface_traction(g, fl, q, wall, 0, ib.reconstruction().kinematics(), s.re, Vec3::Zero());
  const double B = s.omega * s.r1 * s.r1 * s.r2 * s.r2 / (s.r2 * s.r2 - s.r1 * s.r1);
  out.torque = ib.momentum_wrenches(*c.solver)[0].torque[2] / P;
  out.torque_surface = tr.torque[2] / P;
  out.probed = tr.located;
  out.probed_inside = tr.located_inside;
  out.torque_exact = -4.0 * std::numbers::pi * B / s.re;
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

namespace {
// Integrals over the plane i = const of u (volume flux) and of p + u^2 - 2 Re^-1 du/dx (the
// flux of x momentum through it plus the normal stress; one-sided du/dx), trapezoidal in y
// and z. Collective.
std::array<double, 2> x_plane_fluxes(const Grid& g, const FlowState& q, int i, double re) {
  const Box& ob = g.owned();
  std::array<double, 2> sum{0.0, 0.0};
  if (i >= ob.lo[0] && i < ob.hi[0]) {
    const Int3 n = g.n();
    const int di = i == 0 ? 1 : -1;
    auto half_span = [&](int j, int k, int dir) {
      Int3 lo{i, j, k}, hi{i, j, k};
      lo[dir] = std::max(0, lo[dir] - 1);
      hi[dir] = std::min(n[dir] - 1, hi[dir] + 1);
      return 0.5 * (g.x(hi[0], hi[1], hi[2])[dir] - g.x(lo[0], lo[1], lo[2])[dir]);
    };
    for (int k = ob.lo[2]; k < ob.hi[2]; ++k)
      for (int j = ob.lo[1]; j < ob.hi[1]; ++j) {
        const double dudx = (q.u(i + di, j, k) - q.u(i, j, k)) / (g.x(i + di, j, k)[0] - g.x(i, j, k)[0]);
        const double u = q.u(i, j, k), area = half_span(j, k, 1) * half_span(j, k, 2);
        sum[0] += u * area;
        sum[1] += (q.p(i, j, k) + u * u - 2.0 / re * dudx) * area;
      }
  }
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), 2, MPI_DOUBLE, MPI_SUM, g.comm());
  return sum;
}
// x component of the force on whatever lies inside the box of grid planes lo..hi (index
// ranges): the steady momentum balance F = sum over the faces of int (-p n_x + tau_xd n_d -
// u u_d n_d) dS, tau = Re^-1 (grad u + grad u^T) by central differences, trapezoidal on each
// face. Cartesian grids (axis-aligned faces). Collective.
double control_box_force_x(const Grid& g, const FlowState& q, const Int3& lo, const Int3& hi, double re) {
  const Box& ob = g.owned();
  const Field* vel[3] = {&q.u, &q.v, &q.w};
  auto deriv = [&](const Field& f, int i, int j, int k, int d) {
    Int3 a{i, j, k}, b{i, j, k};
    a[d] -= 1;
    b[d] += 1;
    return (f(b[0], b[1], b[2]) - f(a[0], a[1], a[2])) / (g.x(b[0], b[1], b[2])[d] - g.x(a[0], a[1], a[2])[d]);
  };
  auto weight = [&](const Int3& p, int d) {  // trapezoid span along d within [lo, hi]
    Int3 a = p, b = p;
    a[d] = std::max(lo[d], p[d] - 1);
    b[d] = std::min(hi[d], p[d] + 1);
    return 0.5 * (g.x(b[0], b[1], b[2])[d] - g.x(a[0], a[1], a[2])[d]);
  };
  double sum = 0.0;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const double nd = side == 0 ? -1.0 : 1.0;
      const int t1 = (d + 1) % 3, t2 = (d + 2) % 3;
      for_each(ob, [&](int i, int j, int k) {
        const Int3 p{i, j, k};
        if (p[d] != (side == 0 ? lo[d] : hi[d])) return;
        if (p[t1] < lo[t1] || p[t1] > hi[t1] || p[t2] < lo[t2] || p[t2] > hi[t2]) return;
        const double tau = (deriv(q.u, i, j, k, d) + deriv(*vel[d], i, j, k, 0)) / re;
        const double f = -(d == 0 ? q.p(i, j, k) : 0.0) * nd + tau * nd - q.u(i, j, k) * (*vel[d])(i, j, k) * nd;
        sum += f * weight(p, t1) * weight(p, t2);
      });
    }
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, g.comm());
  return sum;
}

// Index of the node nearest to coordinate c on an axis (coordinates increasing).
int nearest_index(const std::vector<double>& axis, double c) {
  int best = 0;
  for (int m = 1; m < static_cast<int>(axis.size()); ++m)
    if (std::fabs(axis[m] - c) < std::fabs(axis[best] - c)) best = m;
  return best;
}
}  // namespace

BandAxis band_axis(double lo, double hi, double band_lo, double band_hi, double h, double growth_at_h0, double h0,
                   int multiple) {
  const double L = hi - lo;
  BandAxis a;
  // Growth ratio 1 + beta h_frac per cell far from the band, h_frac = h0 / L at spacing h0.
  a.stretch = Stretching{Stretching::Kind::band, growth_at_h0 * L / h0, 0.5, (band_lo - lo) / L, (band_hi - lo) / L};
  const double intervals = a.stretch.band_ratio() * L / h;
  a.nodes = 1 + multiple * static_cast<int>(std::ceil(intervals / multiple - 1e-9));
  a.h = a.stretch.band_ratio() * L / (a.nodes - 1);
  return a;
}

SphereFlowRun sphere_flow_run(MPI_Comm comm, const SphereFlowSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double h_req = 1.0 / s.points_per_diameter, h0 = 1.0 / 16.0, a = 0.5;
  const int multiple = 1 << std::max(0, s.multigrid_levels - 1);
  const double up = s.rotating ? s.half_width : s.upstream, down = s.rotating ? s.half_width : s.downstream;
  const double b_up = s.rotating ? s.band_side : s.band_upstream, b_down = s.rotating ? s.band_side : s.band_downstream;
  std::array<BandAxis, 3> ax{
      band_axis(-up, down, -b_up, b_down, h_req, s.growth, h0, multiple),
      band_axis(-s.half_width, s.half_width, -s.band_side, s.band_side, h_req, s.growth, h0, multiple),
      band_axis(-s.half_width, s.half_width, -s.band_side, s.band_side, h_req, s.growth, h0, multiple)};
  const GridRecipe recipe = cartesian_grid({ax[0].nodes, ax[1].nodes, ax[2].nodes}, Vec3(-up, -s.half_width, -s.half_width),
                                           Vec3(down, s.half_width, s.half_width), {false, false, false},
                                           {ax[0].stretch, ax[1].stretch, ax[2].stretch});
  const double h = std::max({ax[0].h, ax[1].h, ax[2].h});
  // Velocity scale U (stream) or Omega a (rotation), length d: the solver's Re is U d / nu.
  const double re_solver = s.rotating ? s.re / a : s.re;
  FluidParams p = s.rotating ? steady_viscous_params(re_solver, 0.0) : lid_cavity_params(re_solver);
  p.tol_residual_abs = 0.0;
  p.tol_divergence = s.tol_divergence;
  p.multigrid_levels = s.multigrid_levels;
  p.ib_volume_flux_correction = s.volume_flux_correction;
  // Stokes flow: beta = (nu / 2h)^2 lets a pressure wave cross a cell in about the pseudo time a
  // viscous step allows; with beta = 1 the continuity residual next to the IB still stood at 0.3
  // after 1000 cycles at d/h 14 while the momentum residual had dropped by 3e-6.
  if (s.rotating) p.beta = std::pow(0.5 / (re_solver * h), 2);
  // Rotation: open faces (p = 0, zero normal velocity gradient). With no-slip walls and linearly
  // extrapolated wall pressure, the stretched box's corners blew up from beta = 4 on.
  BoundaryConditions b =
      BoundaryConditions::all(recipe.layout.periodic, s.rotating ? BoundaryKind::outflow : BoundaryKind::slip);
  if (!s.rotating) {
    b[Face::i_lo].kind = BoundaryKind::inflow_uniform;
    b[Face::i_lo].velocity = Vec3(1, 0, 0);
    b[Face::i_hi].kind = BoundaryKind::outflow;
  }
  FlowCase c = make_flow_case(comm, recipe, p, b);

  const int frequency = sphere_frequency(h, s.edge_over_h);
  std::vector<SurfaceMesh> bodies{icosphere(frequency, a)};
  std::vector<PrescribedMotion> motion(1);
  if (s.rotating) motion[0].angular_velocity = Vec3(0, 0, 1.0 / a);
  ImmersedBodies ib(*c.grid, bodies, motion, ib_options(2.0 * h, s.reconstruction));
  ib.update(*c.solver, 0.0);
  const double u_inf = s.rotating ? 0.0 : 1.0;
  set_initial(c, [u_inf](const Vec3&) { return std::array<double, 4>{0.0, u_inf, 0.0, 0.0}; });

  SphereFlowRun out;
  out.nodes = recipe.layout.n;
  out.h = h;
  out.triangles = static_cast<int>(bodies[0].triangles.size());
  out.stats = ib.stats().reconstruction;
  out.wall_setup = seconds_since(t0);
  out.run.report = c.solver->solve_steady(s.max_cycles, s.relative_drop);
  const Grid& g = *c.grid;
  const FlowState& q = c.solver->state();
  out.traction = ib.traction(*c.solver, 0);
  out.cd = out.traction.force[0] / (std::numbers::pi / 8.0);
  const Wrench balance = ib.momentum_wrenches(*c.solver)[0];
  out.cd_ib_balance = balance.force[0] / (std::numbers::pi / 8.0);
  out.cd_near_probe =
      surface_traction(g, c.solver->flags(), q, bodies[0], 0, ib.reconstruction().kinematics(), re_solver,
                       Vec3::Zero(), 0.75)
          .force[0] /
      (std::numbers::pi / 8.0);
  out.cd_pressure = pressure_force_x(bodies[0], out.traction) / (std::numbers::pi / 8.0);
  out.torque = balance.torque[2];
  out.torque_surface = out.traction.torque[2];
  out.torque_exact = -8.0 * std::numbers::pi / re_solver * (1.0 / a) * a * a * a;  // -8 pi mu Omega a^3
  if (!s.rotating) {
    const auto in = x_plane_fluxes(g, q, 0, re_solver), outlet = x_plane_fluxes(g, q, out.nodes[0] - 1, re_solver);
    out.cd_momentum = (in[1] - outlet[1]) / (std::numbers::pi / 8.0);
    out.volume_flux_imbalance = outlet[0] / in[0] - 1.0;
    // Control box 0.2 d off the sphere's sides, inside the uniform band.
    Int3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      std::vector<double> axis, dummy;
      grid_line(g, d, {0, 0, 0}, q.p, axis, dummy);
      const double b_lo = d == 0 ? -s.band_upstream : -s.band_side, b_hi = d == 0 ? s.band_downstream : s.band_side;
      lo[d] = nearest_index(axis, std::max(b_lo, -0.7));
      hi[d] = nearest_index(axis, std::min(b_hi, 0.7));
    }
    out.cd_control_box = control_box_force_x(g, q, lo, hi, re_solver) / (std::numbers::pi / 8.0);
    // Wake axis: the middle j and k lines hold y = z = 0 (symmetric map, odd node counts).
    grid_line(g, 0, {0, out.nodes[1] / 2, out.nodes[2] / 2}, q.u, out.axis_x, out.axis_u);
    std::vector<double> row;
    grid_line(g, 1, {0, 0, out.nodes[2] / 2}, q.v, out.plane_y, row);
    for (int j = 0; j < out.nodes[1]; ++j) {
      grid_line(g, 0, {0, j, out.nodes[2] / 2}, q.u, out.plane_x, row);
      out.plane_u.insert(out.plane_u.end(), row.begin(), row.end());
      grid_line(g, 0, {0, j, out.nodes[2] / 2}, q.v, out.plane_x, row);
      out.plane_v.insert(out.plane_v.end(), row.begin(), row.end());
    }
    bool reversed = false;
    for (std::size_t m = 1; m < out.axis_x.size(); ++m) {
      if (out.axis_x[m - 1] <= a) continue;  // on or inside the sphere
      if (out.axis_u[m - 1] < 0.0) reversed = true;
      if (reversed && out.axis_u[m - 1] < 0.0 && out.axis_u[m] >= 0.0) {
        const double x0 = out.axis_x[m - 1] -
                          out.axis_u[m - 1] * (out.axis_x[m] - out.axis_x[m - 1]) / (out.axis_u[m] - out.axis_u[m - 1]);
        out.recirculation_length = x0 - a;
        break;
      }
    }
  }
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

TranslatingSphereRun translating_sphere_run(MPI_Comm comm, const TranslatingSphereSetup& s,
                                            const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const double h_req = 1.0 / s.points_per_diameter, h0 = 1.0 / 16.0, a = 0.5;
  const int multiple = 1 << std::max(0, s.multigrid_levels - 1);
  const double x_hi = s.travel + s.ahead;
  std::array<BandAxis, 3> ax{
      band_axis(-s.behind, x_hi, -0.75, s.travel + 1.0, h_req, s.growth, h0, multiple),
      band_axis(-s.half_width, s.half_width, -0.75, 0.75, h_req, s.growth, h0, multiple),
      band_axis(-s.half_width, s.half_width, -0.75, 0.75, h_req, s.growth, h0, multiple)};
  const GridRecipe recipe =
      cartesian_grid({ax[0].nodes, ax[1].nodes, ax[2].nodes}, Vec3(-s.behind, -s.half_width, -s.half_width),
                     Vec3(x_hi, s.half_width, s.half_width), {false, false, false},
                     {ax[0].stretch, ax[1].stretch, ax[2].stretch});
  const double h = std::max({ax[0].h, ax[1].h, ax[2].h});
  const int steps = static_cast<int>(std::ceil(s.travel / (s.body_cfl * h) - 1e-9));
  const double dt = s.travel / steps;
  FluidParams p = lid_cavity_params(s.re);
  // At (1.5 U / dt)^2 (576 on d/h 8) the quick run blew up after 6 d of travel; at 16 times that
  // it completes the 10 d (docs/validation.md, translating_sphere).
  p.beta = s.beta > 0.0 ? s.beta : std::pow(6.0 / dt, 2);
  // The momentum dissipation scales with sqrt(beta) |S|: at this beta it would be some ten times
  // the viscous term at the grid scale (docs/fsi.md). The cell Reynolds number is 2.5 at d/h 8.
  p.eps4_momentum = 0.0;
  p.multigrid_levels = s.multigrid_levels;
  p.max_pseudo_iterations = s.max_cycles;
  p.tol_residual_rel = s.tol_residual_rel;
  p.tol_residual_abs = 0.0;
  p.tol_divergence = s.tol_divergence;
  p.tol_update = s.tol_update;
  p.ib_volume_flux_correction = s.volume_flux_correction;
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::slip);
  b[Face::i_hi].kind = BoundaryKind::inflow_uniform;  // fluid at rest ahead of the sphere
  b[Face::i_hi].velocity = Vec3::Zero();
  b[Face::i_lo].kind = BoundaryKind::outflow;
  FlowCase c = make_flow_case(comm, recipe, p, b);

  const int frequency = sphere_frequency(h, s.edge_over_h);
  std::vector<PrescribedMotion> motion(1);
  motion[0].velocity = Vec3(1, 0, 0);
  ImmersedBodies ib(*c.grid, {icosphere(frequency, a)}, motion, ib_options(2.0 * h, s.reconstruction));
  ib.update(*c.solver, 0.0);
  set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });

  TranslatingSphereRun out;
  out.nodes = recipe.layout.n;
  out.h = h;
  out.dt = dt;
  out.beta = p.beta;
  out.triangles = static_cast<int>(ib.surfaces()[0].triangles.size());
  const double q_ref = std::numbers::pi / 8.0;  // rho U^2 pi d^2 / 8
  for (int n = 1; n <= steps; ++n) {
    ib.update(*c.solver, n * out.dt);
    out.wall_update += ib.stats().seconds;
    out.fresh_nodes += ib.stats().classification.fresh_nodes;
    out.fresh_forced += ib.stats().classification.fresh_forced;
    out.dead_nodes += ib.stats().classification.dead_nodes;
    const StepReport r = c.solver->step(out.dt);
    out.pseudo_iterations += r.pseudo_iterations;
    out.unconverged_steps += !r.converged;
    out.cycles.push_back(r.pseudo_iterations);
    out.max_divergence = std::max(out.max_divergence, r.divergence);
    out.outflow_flux.push_back(-x_plane_fluxes(*c.grid, c.solver->state(), 0, s.re)[0] / (std::numbers::pi / 4.0));
    const SurfaceTraction tr = ib.traction(*c.solver, 0);
    out.t.push_back(c.solver->time());
    out.cd.push_back(-tr.force[0] / q_ref);
    out.cd_balance.push_back(-ib.momentum_wrenches(*c.solver)[0].force[0] / q_ref);
    out.cd_pressure.push_back(-pressure_force_x(ib.surfaces()[0], tr) / q_ref);
    if (progress) progress(n, steps);
  }
  // Mean and peak-to-peak / mean over the last two diameters of travel (U = 1: t > travel - 2).
  auto last_two = [&](const std::vector<double>& cd, double& mean, double& oscillation) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
    int count = 0;
    for (std::size_t n = 0; n < out.t.size(); ++n) {
      if (out.t[n] < s.travel - 2.0 - 1e-9) continue;
      lo = std::min(lo, cd[n]);
      hi = std::max(hi, cd[n]);
      sum += cd[n];
      ++count;
    }
    mean = count > 0 ? sum / count : 0.0;
    oscillation = count > 0 ? (hi - lo) / std::fabs(mean) : 0.0;
  };
  last_two(out.cd, out.cd_mean, out.force_oscillation);
  last_two(out.cd_balance, out.cd_balance_mean, out.force_oscillation_balance);
  out.wall_seconds = seconds_since(t0);
  return out;
}

// ------------------------------------------------------------ Stokes array ---

ReconstructionOptions case_file_reconstruction() {
  ReconstructionOptions r;
  r.profile = ReconstructionOptions::Profile::quadratic;
  r.require_all_fluid = false;
  return r;
}

double simple_cubic_array_drag(double c) {
  const double t = std::cbrt(c);
  return 1.0 / (1.0 - 1.7601 * t + c - 1.5593 * c * c + 3.9799 * std::pow(t, 8) - 3.0734 * std::pow(t, 10));
}

StokesArrayRun stokes_array_run(MPI_Comm comm, const StokesArraySetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double a = 0.5, L = s.cell;
  const int n = static_cast<int>(std::lround(L * s.points_per_diameter));
  const GridRecipe recipe =
      cartesian_grid({n, n, n}, Vec3::Constant(-0.5 * L), Vec3::Constant(0.5 * L), {true, true, true});
  StokesArrayRun out;
  out.nodes = n;
  out.h = L / n;
  out.concentration = std::numbers::pi / (6.0 * L * L * L);
  out.k_exact = simple_cubic_array_drag(out.concentration);
  FluidParams p = steady_viscous_params(s.re, 0.0);
  p.tol_divergence = s.tol_divergence;
  p.multigrid_levels = s.multigrid_levels;
  p.beta = std::pow(0.5 / (s.re * out.h), 2);  // as the rotating sphere: (nu / 2h)^2
  const double f = 6.0 * std::numbers::pi / s.re * a * out.k_exact / (L * L * L);
  p.body_force = Vec3(f, 0.0, 0.0);
  FlowCase c = make_flow_case(comm, recipe, p, BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::periodic));

  const SurfaceMesh sphere = icosphere(sphere_frequency(out.h, s.edge_over_h), a);
  out.triangles = static_cast<int>(sphere.triangles.size());
  ImmersedBodies ib(*c.grid, {sphere}, std::vector<PrescribedMotion>(1), ib_options(2.0 * out.h, s.reconstruction));
  ib.update(*c.solver, 0.0);
  set_initial(c, [](const Vec3&) { return std::array<double, 4>{0.0, 0.0, 0.0, 0.0}; });
  out.run.report = c.solver->solve_steady(s.max_cycles, s.relative_drop);

  const Grid& g = *c.grid;
  const double* vol = c.solver->metrics().volume.data();
  const double* u = c.solver->state().u.data();
  double sums[2] = {0.0, 0.0};
  for_each(g.owned(), [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    sums[0] += vol[o] * u[o];
    sums[1] += vol[o];
  });
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm);
  out.mean_velocity = sums[0] / sums[1];
  out.k = f * L * L * L * s.re / (6.0 * std::numbers::pi * a * out.mean_velocity);
  const double fluid_volume = L * L * L - enclosed_volume(sphere.vertices, sphere.triangles);
  out.balance_over_driving = ib.momentum_wrenches(*c.solver)[0].force[0] / (f * fluid_volume);
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace hibmpm::verification
