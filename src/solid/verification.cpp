#include "solid/verification.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hibmpm {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double max_speed(const MaterialPoints& p) {
  double v = 0;
  for (const Vec3& u : p.v) v = std::max(v, u.norm());
  return v;
}

// Dynamic relaxation at one pressure: steps at the stable dt until the fastest point is slower
// than vtol (checked every 50 steps). Returns the step count and whether it converged.
std::pair<long, bool> relax(MpmSolver& s, double p, double vtol, long max_steps) {
  s.set_pressure(p);
  for (long n = 0; n < max_steps; ++n) {
    s.step(s.stable_dt());
    if (n % 50 == 49 && max_speed(s.points()) < vtol) return {n + 1, true};
  }
  return {max_steps, false};
}
}  // namespace

double balloon_pressure(const MembraneMooneyRivlin& law, double r0, double l) {
  return 4.0 * (law.h0 / r0) * (1.0 / l - std::pow(l, -7)) * (law.c1 + law.c2 * l * l);
}

InflationRun inflate_sphere(int frequency, MembraneModel model, const std::vector<double>& lambdas,
                            const InflationSetup& su) {
  const auto t0 = std::chrono::steady_clock::now();
  const SurfaceMesh mesh = icosphere(frequency, su.r0);
  double edge = 0;
  for (const Tri& t : mesh.triangles) edge += (mesh.vertices[t[1]] - mesh.vertices[t[0]]).norm();
  edge /= double(mesh.triangles.size());
  MpmParams prm;
  prm.h = su.cell_factor * edge;
  prm.flip = 0.0;  // PIC: damps the point modes the grid does not see (FLIP leaves them ringing)
  prm.cfl = 0.2;
  prm.local_damping = su.damping;
  MpmSolver solver(mesh, su.law, su.areal_density, model, prm);
  const double V0 = enclosed_volume(mesh.vertices, mesh.triangles);
  const double r0 = mean_vertex_radius(mesh.vertices);
  const double cm = std::sqrt(su.law.area_modulus() / su.areal_density);
  InflationRun run;
  run.triangles = int(mesh.triangles.size());
  for (double l : lambdas) {  // pressure raised in increments, each relaxed from the previous state
    const double p = balloon_pressure(su.law, su.r0, l);
    const auto [steps, ok] = relax(solver, p, su.vtol * cm, su.max_steps);
    const double lv = std::cbrt(enclosed_volume(solver.points().x, mesh.triangles) / V0);
    run.points.push_back({p, l, mean_vertex_radius(solver.points().x) / r0, lv, steps, ok});
  }
  run.seconds = seconds_since(t0);
  return run;
}

BarResult bar_vibration(const BarSetup& su) {
  const double L = 1.0, E = 1.0, rho = 1.0, h = L / su.cells, b = 2 * h;
  const NeoHookean mat{E / 4.0, E / 3.0};  // mu = E/2, k = E/3: nu = 0
  MaterialPoints pts = fill_volume(box_surface(Vec3(0, 0, 0), Vec3(L, b, b)), h / 2, rho);
  const double c = std::sqrt(E / rho), v0 = su.amplitude * c;
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = Vec3(v0 * std::cos(std::numbers::pi * pts.x[s].x() / L), 0, 0);
  MpmParams prm;
  prm.h = h;
  prm.flip = su.flip;
  prm.cfl = 0.2;
  MpmSolver solver(pts, mat, rho, prm);
  const double dt = solver.stable_dt();
  BarResult r;
  r.period_exact = 2 * L / c;
  r.points = long(pts.size());
  // End separation minus its initial value: proportional to sin(w t) for mode 1 (even modes cancel).
  auto ends = [&]() {
    double lo = 0, hi = 0;
    int nl = 0, nr = 0;
    for (std::size_t s = 0; s < solver.points().size(); ++s) {
      const double X = pts.x[s].x();
      if (X < h / 2) lo += solver.points().x[s].x(), ++nl;
      if (X > L - h / 2) hi += solver.points().x[s].x(), ++nr;
    }
    return hi / nr - lo / nl;
  };
  const double d0 = ends();
  const double e0 = solver.kinetic_energy() + solver.strain_energy();
  double prev = 0, t = 0;
  std::vector<double> crossings;
  r.steps = long(std::ceil(su.periods * r.period_exact / dt));
  const long every = std::max(1L, r.steps / std::max(1, su.samples));
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 0; n < r.steps; ++n) {
    solver.step(dt);
    t += dt;
    const double d = ends() - d0;
    if (n > 0 && ((prev < 0) != (d < 0))) crossings.push_back(t - dt * d / (d - prev));
    prev = d;
    const double e = solver.kinetic_energy() + solver.strain_energy();
    r.energy_drift = std::max(r.energy_drift, std::abs(e - e0) / e0);
    if (n % every == 0) {
      r.t.push_back(t);
      r.displacement.push_back(d);
      r.energy.push_back(e);
    }
  }
  r.seconds = seconds_since(t0);
  if (crossings.size() < 2) throw std::runtime_error("bar_vibration: fewer than two zero crossings");
  // Zero crossings are half a period apart.
  r.period = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  return r;
}

FreeBodyResult free_body(const FreeBodySetup& su) {
  const double R = 0.5;
  MaterialPoints pts = fill_volume(icosphere(su.frequency, R), su.h / 2, 1.0, Vec3(0.013, 0.007, 0.003));
  const Vec3 V(0.3, 0.1, -0.05), omega(0.2, -0.3, 1.0);
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = V + omega.cross(pts.x[s]);
  MpmParams prm;
  prm.h = su.h;
  prm.transfer = su.transfer;
  prm.flip = su.flip;
  prm.mass_cutoff = su.mass_cutoff;
  MpmSolver solver(pts, neo_hookean_from_young(10.0, 0.3), 1.0, prm);
  const Vec3 P0 = solver.linear_momentum(), L0 = solver.angular_momentum();
  const double E0 = solver.kinetic_energy();
  const double dt = solver.stable_dt();
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < su.steps; ++n) solver.step(dt);
  FreeBodyResult r;
  r.seconds = seconds_since(t0);
  r.points = long(pts.size());
  r.dP = (solver.linear_momentum() - P0).norm() / P0.norm();
  r.dL = (solver.angular_momentum() - L0).norm() / L0.norm();
  r.dE = (solver.kinetic_energy() + solver.strain_energy()) / E0 - 1;
  return r;
}

std::vector<Vec3> linear_drag_forces(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                                     const std::vector<Tri>& tris, double c) {
  const std::vector<double> a = vertex_areas(x, tris);
  std::vector<Vec3> f(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) f[i] = -c * a[i] * v[i];
  return f;
}

DragResult rigid_vs_stiff(const DragSetup& su) {
  const auto t0 = std::chrono::steady_clock::now();
  const SurfaceMesh mesh = icosphere(su.frequency, su.radius);
  // Rigid body: mass properties of the polyhedron.
  RigidBody rigid(mesh, solid_mass_properties(mesh, su.density));
  rigid.set_gravity(su.gravity);
  rigid.set_velocity(su.velocity, su.omega);
  // MPM body: interior lattice points plus the surface vertices as points carrying the traction.
  MaterialPoints pts = fill_volume(mesh, su.h / 2, su.density);
  const std::size_t first = add_surface_points(pts, mesh, su.h / 4);
  const double M = total_mass(pts);
  Vec3 xc = Vec3::Zero();
  for (std::size_t s = 0; s < pts.size(); ++s) xc += pts.m[s] * pts.x[s] / M;
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = su.velocity + su.omega.cross(pts.x[s] - xc);
  MpmParams prm;
  prm.h = su.h;
  prm.transfer = Transfer::Apic;  // conserves angular momentum: the spin is not damped by the transfer
  prm.mass_cutoff = 0.0;
  prm.gravity = su.gravity;
  MpmSolver mpm(pts, neo_hookean_from_young(su.young, su.poisson), su.density, prm);

  DragResult r;
  r.mpm_points = long(pts.size());
  r.mass_rel_diff = M / rigid.mass() - 1.0;
  auto mpm_centre = [&]() {
    Vec3 c = Vec3::Zero();
    const MaterialPoints& p = mpm.points();
    for (std::size_t s = 0; s < p.size(); ++s) c += p.m[s] * p.x[s];
    return Vec3(c / M);
  };
  const std::size_t nv = mesh.vertices.size();
  std::vector<Vec3> xs(nv), vs(nv);
  const long steps = std::lround(su.end / su.dt);
  const long every = std::max(1L, steps / std::max(1, su.samples));
  const Vec3 x0 = rigid.centre();
  double span = 0, diff = 0;
  for (long n = 0; n <= steps; ++n) {
    const Vec3 xr = rigid.centre(), xm = mpm_centre();
    span = std::max(span, (xr - x0).norm());
    diff = std::max(diff, (xr - xm).norm());
    for (std::size_t s = 0; s < first; ++s) r.max_strain = std::max(r.max_strain, mpm.points().E[s].norm());
    for (std::size_t s = first; s < mpm.points().size(); ++s)
      r.max_strain_surface = std::max(r.max_strain_surface, mpm.points().E[s].norm());
    if (n % every == 0 || n == steps) {
      r.t.push_back(double(n) * su.dt);
      r.rigid.push_back(xr);
      r.mpm.push_back(xm);
    }
    if (n == steps) break;
    // The same traction law on both: forces from the surface nodes' state at the step's start.
    rigid.step(su.dt, linear_drag_forces(rigid.node_positions(), rigid.node_velocities(), mesh.triangles, su.drag));
    MaterialPoints& p = mpm.points();
    for (std::size_t v = 0; v < nv; ++v) xs[v] = p.x[first + v], vs[v] = p.v[first + v];
    const std::vector<Vec3> f = linear_drag_forces(xs, vs, mesh.triangles, su.drag);
    for (std::size_t v = 0; v < nv; ++v) p.f_ext[first + v] = f[v];
    r.mpm_steps += mpm.advance(su.dt);
  }
  r.max_rel_diff = span > 0 ? diff / span : 0.0;
  r.seconds = seconds_since(t0);
  return r;
}

}  // namespace hibmpm
