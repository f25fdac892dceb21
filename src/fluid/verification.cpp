#include "fluid/verification.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "grid/grid.hpp"
#include "grid/metrics.hpp"

namespace hibmpm::verification {

namespace {

constexpr double kPi = std::numbers::pi;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ErrorNorms reduce_norms(MPI_Comm comm, double max, double sum_ve2, double sum_v) {
  double loc[2] = {sum_ve2, sum_v}, all[2];
  MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_SUM, comm);
  double gmax = 0.0;
  MPI_Allreduce(&max, &gmax, 1, MPI_DOUBLE, MPI_MAX, comm);
  return {gmax, all[1] > 0.0 ? std::sqrt(all[0] / all[1]) : 0.0};
}

}  // namespace

// ---------------------------------------------------------------- common ---

void grid_line(const Grid& g, int dir, Int3 at, const Field& f, std::vector<double>& coord,
               std::vector<double>& vals) {
  const int n = g.n()[dir];
  coord.assign(std::size_t(n), 0.0);
  vals.assign(std::size_t(n), 0.0);
  for (int m = 0; m < n; ++m) {
    Int3 p = at;
    p[dir] = m;
    if (!g.owned().contains(p[0], p[1], p[2])) continue;
    coord[m] = g.x(p[0], p[1], p[2])[dir];
    vals[m] = f(p[0], p[1], p[2]);
  }
  MPI_Allreduce(MPI_IN_PLACE, coord.data(), n, MPI_DOUBLE, MPI_SUM, g.comm());
  MPI_Allreduce(MPI_IN_PLACE, vals.data(), n, MPI_DOUBLE, MPI_SUM, g.comm());
}

FlowCase make_flow_case(MPI_Comm comm, const GridRecipe& recipe, const FluidParams& params,
                        const BoundaryConditions& bcs) {
  FlowCase c;
  c.grid = std::make_unique<Grid>(comm, recipe.layout, recipe.map);
  c.metrics = std::make_unique<Metrics>(*c.grid);
  c.solver = std::make_unique<FluidSolver>(*c.grid, *c.metrics, params, bcs);
  return c;
}

void fill_state(const Grid& g, const PointFunction& f, FlowState& q) {
  for_each(g.owned(), [&](int i, int j, int k) {
    const std::array<double, 4> v = f(g.x(i, j, k));
    for (int comp = 0; comp < 4; ++comp) q[comp](i, j, k) = v[comp];
  });
}

void set_initial(FlowCase& c, const PointFunction& f) {
  fill_state(*c.grid, f, c.solver->state());
  c.solver->initialize();
}

ErrorNorms velocity_error(const FlowCase& c, const PointFunction& exact) {
  const Grid& g = *c.grid;
  const FlowState& q = c.solver->state();
  double emax = 0.0, s2 = 0.0, sv = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    const std::array<double, 4> v = exact(g.x(i, j, k));
    double e2 = 0.0;
    for (int comp = 1; comp < 4; ++comp) {
      const double e = q[comp](i, j, k) - v[comp];
      emax = std::max(emax, std::fabs(e));
      e2 += e * e;
    }
    const double vol = c.metrics->volume(i, j, k);
    s2 += vol * e2;
    sv += vol;
  });
  return reduce_norms(g.comm(), emax, s2, sv);
}

VelocitySnapshot velocity_snapshot(const FlowCase& c) {
  VelocitySnapshot s;
  const FlowState& q = c.solver->state();
  for_each(c.grid->owned(), [&](int i, int j, int k) {
    for (int comp = 1; comp < 4; ++comp) s.velocity.push_back(q[comp](i, j, k));
    s.volume.push_back(c.metrics->volume(i, j, k));
  });
  return s;
}

ErrorNorms snapshot_difference(MPI_Comm comm, const VelocitySnapshot& a, const VelocitySnapshot& b) {
  if (a.velocity.size() != b.velocity.size())
    throw std::invalid_argument("snapshot_difference: snapshots of different grids or decompositions");
  double emax = 0.0, s2 = 0.0, sv = 0.0;
  for (std::size_t n = 0; n < a.volume.size(); ++n) {
    double e2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double e = a.velocity[3 * n + c] - b.velocity[3 * n + c];
      emax = std::max(emax, std::fabs(e));
      e2 += e * e;
    }
    s2 += a.volume[n] * e2;
    sv += a.volume[n];
  }
  return reduce_norms(comm, emax, s2, sv);
}

std::vector<double> gather_natural(const Field& f) {
  const Grid& g = f.grid();
  std::vector<double> mine;
  std::vector<long long> idx;
  for_each(g.owned(), [&](int i, int j, int k) {
    mine.push_back(f(i, j, k));
    idx.push_back((1LL * k * g.n()[1] + j) * g.n()[0] + i);
  });
  const int size = mpi_size(g.comm()), rank = mpi_rank(g.comm());
  int count = int(mine.size());
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, g.comm());
  int total = 0;
  for (int r = 0; r < size; ++r) displs[r] = total, total += counts[r];
  std::vector<double> vals(rank == 0 ? total : 0);
  std::vector<long long> where(rank == 0 ? total : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, vals.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, g.comm());
  MPI_Gatherv(idx.data(), count, MPI_LONG_LONG, where.data(), counts.data(), displs.data(), MPI_LONG_LONG, 0,
              g.comm());
  std::vector<double> out;
  if (rank == 0) {
    out.assign(std::size_t(g.node_count()), 0.0);
    for (int q = 0; q < total; ++q) out[std::size_t(where[q])] = vals[q];
  }
  return out;
}

double observed_order(double e_coarse, double e_fine, double ratio) {
  return std::log(e_coarse / e_fine) / std::log(ratio);
}

double fitted_order(const std::vector<double>& h, const std::vector<double>& e) {
  const std::size_t n = std::min(h.size(), e.size());
  if (n < 2) return std::nan("");
  double mh = 0.0, me = 0.0;
  for (std::size_t i = 0; i < n; ++i) mh += std::log(h[i]), me += std::log(e[i]);
  mh /= double(n);
  me /= double(n);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    num += (std::log(h[i]) - mh) * (std::log(e[i]) - me);
    den += (std::log(h[i]) - mh) * (std::log(h[i]) - mh);
  }
  return num / den;
}

double interpolate_cubic(const std::vector<double>& x, const std::vector<double>& f, double xq) {
  const int n = int(x.size());
  if (n < 2 || f.size() != x.size()) throw std::invalid_argument("interpolate_cubic: need >= 2 matching points");
  // Interval [x_m, x_{m+1}] containing xq (clamped), then the 4-point stencil m-1..m+2.
  int m = int(std::upper_bound(x.begin(), x.end(), xq) - x.begin()) - 1;
  m = std::clamp(m, 0, n - 2);
  const int w = n >= 4 ? 4 : 2;
  int lo = w == 4 ? std::clamp(m - 1, 0, n - 4) : m;
  double s = 0.0;
  for (int a = lo; a < lo + w; ++a) {
    double l = 1.0;
    for (int b = lo; b < lo + w; ++b)
      if (b != a) l *= (xq - x[b]) / (x[a] - x[b]);
    s += l * f[a];
  }
  return s;
}

// ----------------------------------------------------------- Taylor-Green ---

std::array<double, 4> taylor_green_exact(const Vec3& x, double t, double re) {
  const double f = std::exp(-2.0 * t / re);
  return {0.25 * (std::cos(2 * x[0]) + std::cos(2 * x[1])) * f * f, std::sin(x[0]) * std::cos(x[1]) * f,
          -std::cos(x[0]) * std::sin(x[1]) * f, 0.0};
}

GridRecipe taylor_green_grid(int n, double skew) {
  const double lz = 4.0 * 2.0 * kPi / n;
  GridRecipe r = cartesian_grid({n, n, 4}, Vec3(0, 0, 0), Vec3(2 * kPi, 2 * kPi, lz), {true, true, true});
  if (skew > 0.0) {
    auto base = r.map;
    r.map = [=](int i, int j, int k) {
      Vec3 x = base(i, j, k);
      const double s = skew * std::sin(x[0]) * std::sin(x[1]);
      x[0] += s;
      x[1] += 0.5 * s;
      return x;
    };
  }
  return r;
}

FluidParams taylor_green_params(double re, double beta) {
  FluidParams p;
  p.reynolds = re;
  p.beta = beta;
  p.eps4_continuity = 1.0 / 32.0;
  p.cfl = 2.5;
  p.vnn = 0.5;
  p.max_pseudo_iterations = 5000;
  p.tol_residual_rel = 0.0;
  p.tol_residual_abs = 1e-10;
  p.tol_divergence = 1e-9;
  p.tol_update = 1e-10;
  return p;
}

TaylorGreenRun taylor_green_run(MPI_Comm comm, const TaylorGreenSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const GridRecipe recipe = taylor_green_grid(s.n, s.skew);
  FlowCase c = make_flow_case(comm, recipe, taylor_green_params(s.re, s.beta),
                              BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::periodic));
  const double re = s.re;
  set_initial(c, [re](const Vec3& x) { return taylor_green_exact(x, 0.0, re); });
  if (s.exact_start) {
    FlowState qm(*c.grid, "m_");
    const double dt = s.dt;
    fill_state(*c.grid, [re, dt](const Vec3& x) { return taylor_green_exact(x, -dt, re); }, qm);
    c.solver->restore(c.solver->state(), c.solver->state(), qm, {s.dt, true, std::nullopt}, 0.0, 0);
  }
  TaylorGreenRun out;
  for (int step = 0; step < s.steps; ++step) {
    const StepReport r = c.solver->step(s.dt);
    out.pseudo_iterations += r.pseudo_iterations;
    if (!r.converged) ++out.unconverged_steps;
    if (!r.converged && out.converged) {
      out.converged = false;
      out.failure = fmt::format("n={} step {}: not converged after {} pseudo iterations (residual {:.3e}, div {:.3e})",
                                s.n, step, r.pseudo_iterations, r.residual, r.divergence);
    }
  }
  const double t = c.solver->time();
  out.error = velocity_error(c, [re, t](const Vec3& x) { return taylor_green_exact(x, t, re); });
  out.snapshot = velocity_snapshot(c);
  out.wall_seconds = seconds_since(t0);
  return out;
}

// ------------------------------------------------- Taylor-Green Re = 1600 ---

namespace {
// Volume-weighted mean kinetic energy <|v|^2 / 2> over the periodic box (every node once).
double mean_kinetic_energy(const FlowCase& c) {
  const FlowState& q = c.solver->state();
  const Grid& g = *c.grid;
  double local[2] = {0.0, 0.0}, sum[2];
  for_each(g.owned(), [&](int i, int j, int k) {
    const double vol = c.metrics->volume(i, j, k);
    const double u = q.u(i, j, k), v = q.v(i, j, k), w = q.w(i, j, k);
    local[0] += vol * 0.5 * (u * u + v * v + w * w);
    local[1] += vol;
  });
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, g.comm());
  return sum[0] / sum[1];
}
}  // namespace

TaylorGreen3dRun taylor_green_3d_run(MPI_Comm comm, const TaylorGreen3dSetup& s,
                                     const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const double L = 2.0 * kPi;
  const GridRecipe recipe = cartesian_grid({s.n, s.n, s.n}, Vec3(0, 0, 0), Vec3(L, L, L), {true, true, true});
  FluidParams p = lid_cavity_params(s.re);
  p.beta = s.beta;
  p.eps4_momentum = s.eps4_momentum;
  p.multigrid_levels = s.multigrid_levels;
  p.max_pseudo_iterations = 200;
  p.tol_residual_rel = 1e-4;
  p.tol_residual_abs = 1e-8;
  p.tol_divergence = 1e-5;
  p.tol_update = 1e-7;
  FlowCase c = make_flow_case(comm, recipe, p, BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::periodic));
  set_initial(c, [](const Vec3& x) {
    return std::array<double, 4>{
        (std::cos(2 * x[0]) + std::cos(2 * x[1])) * (std::cos(2 * x[2]) + 2.0) / 16.0,
        std::sin(x[0]) * std::cos(x[1]) * std::cos(x[2]), -std::cos(x[0]) * std::sin(x[1]) * std::cos(x[2]), 0.0};
  });
  TaylorGreen3dRun out;
  out.t.push_back(0.0);
  out.energy.push_back(mean_kinetic_energy(c));
  const int steps = int(std::lround(s.t_end / s.dt));
  for (int step = 0; step < steps; ++step) {
    const StepReport r = c.solver->step(s.dt);
    out.pseudo_iterations += r.pseudo_iterations;
    if (!r.converged) ++out.unconverged_steps;
    out.t.push_back(c.solver->time());
    out.energy.push_back(mean_kinetic_energy(c));
    const std::size_t m = out.t.size() - 1;
    out.t_mid.push_back(0.5 * (out.t[m] + out.t[m - 1]));
    out.dissipation.push_back(-(out.energy[m] - out.energy[m - 1]) / (out.t[m] - out.t[m - 1]));
    if (progress) progress(step + 1, steps);
  }
  // Peak of -dE/dt: the largest sample, refined by the parabola through it and its neighbours.
  const auto& d = out.dissipation;
  std::size_t im = 0;
  for (std::size_t i = 1; i < d.size(); ++i)
    if (d[i] > d[im]) im = i;
  out.peak_dissipation = d.empty() ? 0.0 : d[im];
  out.peak_time = d.empty() ? 0.0 : out.t_mid[im];
  if (im > 0 && im + 1 < d.size()) {
    const double a = d[im - 1], b = d[im], cc = d[im + 1], den = a - 2 * b + cc;
    if (den < 0.0) {
      const double x = 0.5 * (a - cc) / den;  // offset in samples, |x| <= 1/2
      out.peak_time += x * s.dt;
      out.peak_dissipation = b - 0.25 * (a - cc) * x;
    }
  }
  out.wall_seconds = seconds_since(t0);
  return out;
}

// -------------------------------------------------------------- Poiseuille ---

PoiseuilleRun poiseuille_run(MPI_Comm comm, const PoiseuilleSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double h = 1.0 / (s.ny - 1);
  const GridRecipe recipe = cartesian_grid({4, s.ny, 4}, Vec3(0, 0, 0), Vec3(4 * h, 1.0, 4 * h), {true, false, true});
  FluidParams p;
  p.reynolds = s.re;
  p.beta = 1.0;
  p.body_force = Vec3(8.0 * s.umax / s.re, 0.0, 0.0);
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  p.tol_residual_abs = 1e-9;
  p.tol_divergence = 1e-9;
  FlowCase c = make_flow_case(comm, recipe, p, BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip));
  set_initial(c, [](const Vec3&) { return std::array<double, 4>{0, 0, 0, 0}; });
  PoiseuilleRun out;
  out.run.report = c.solver->solve_steady(s.max_iterations, 0.0);
  const double umax = s.umax;
  out.run.error =
      velocity_error(c, [umax](const Vec3& x) { return std::array<double, 4>{0, 4.0 * umax * x[1] * (1.0 - x[1]), 0, 0}; });
  grid_line(*c.grid, 1, {0, 0, 0}, c.solver->state().u, out.y, out.u);
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

// ----------------------------------------------------------------- Couette ---

std::array<double, 4> couette_exact(const CouetteSetup& s, const Vec3& x) {
  const double r1 = s.r1, r2 = s.r2, om = s.omega;
  const double A = -om * r1 * r1 / (r2 * r2 - r1 * r1), B = om * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1);
  const double r = std::hypot(x[0], x[1]), ut = A * r + B / r;
  // p = int u_theta^2 / r dr (up to a constant)
  const double pr = A * A * r * r / 2 + 2 * A * B * std::log(r) - B * B / (2 * r * r);
  return {pr, -ut * x[1] / r, ut * x[0] / r, 0.0};
}

FluidParams steady_viscous_params(double re, double tol_residual_abs) {
  FluidParams p;
  p.reynolds = re;
  p.beta = 1.0;
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  p.tol_residual_abs = tol_residual_abs;
  p.tol_divergence = 1e-8;
  return p;
}

SteadyRun couette_run(MPI_Comm comm, const CouetteSetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double hr = (s.r2 - s.r1) / (s.nr - 1);
  const GridRecipe recipe = annulus_grid({s.nr, s.ntheta, 4}, s.r1, s.r2, 0.0, 4 * hr, true);
  const FluidParams p = steady_viscous_params(s.re, s.tol_residual_abs);
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip);
  b[Face::i_lo].kind = BoundaryKind::moving_wall;
  b[Face::i_lo].angular_velocity = Vec3(0, 0, s.omega);
  FlowCase c = make_flow_case(comm, recipe, p, b);
  auto exact = [s](const Vec3& x) { return couette_exact(s, x); };
  set_initial(c, exact);
  SteadyRun out;
  out.report = c.solver->solve_steady(s.max_iterations, 0.0);
  out.error = velocity_error(c, exact);
  out.wall_seconds = seconds_since(t0);
  return out;
}

// ----------------------------------------------------------- lid cavity ---

FlowCase make_lid_cavity(MPI_Comm comm, int n, const FluidParams& params, double stretch) {
  std::array<Stretching, 3> st{};
  if (stretch > 0.0)
    for (auto& a : st) a = Stretching{Stretching::Kind::both_ends, stretch, 0.5};
  const GridRecipe recipe = cartesian_grid({n, n, n}, Vec3(0, 0, 0), Vec3(1, 1, 1), {false, false, false}, st);
  BoundaryConditions b = BoundaryConditions::all(recipe.layout.periodic, BoundaryKind::no_slip);
  b[Face::j_hi].kind = BoundaryKind::moving_wall;
  b[Face::j_hi].velocity = Vec3(1, 0, 0);
  FlowCase c = make_flow_case(comm, recipe, params, b);
  set_initial(c, [](const Vec3&) { return std::array<double, 4>{0, 0, 0, 0}; });
  return c;
}

FluidParams lid_cavity_params(double re) {
  FluidParams p;
  p.reynolds = re;
  p.beta = 1.0;
  p.eps4_continuity = 1.0 / 32.0;
  p.eps4_momentum = 1.0 / 64.0;
  p.residual_smoothing = true;
  p.cfl = 4.0;
  p.vnn = 1.0;
  p.multigrid_levels = 6;
  return p;
}

CavityProfiles cavity_centrelines(const FlowCase& c) {
  const Grid& g = *c.grid;
  const Int3& n = g.n();
  if (n[0] % 2 == 0 || n[1] % 2 == 0 || n[2] % 2 == 0)
    throw std::invalid_argument("cavity_centrelines: needs an odd node count (the centre must be a node)");
  const Int3 mid{n[0] / 2, n[1] / 2, n[2] / 2};
  CavityProfiles p;
  grid_line(g, 1, mid, c.solver->state().u, p.y, p.u);
  grid_line(g, 0, mid, c.solver->state().v, p.x, p.v);
  return p;
}

CavityRun lid_cavity_run(MPI_Comm comm, const CavitySetup& s) {
  const auto t0 = std::chrono::steady_clock::now();
  FlowCase c = make_lid_cavity(comm, s.n, s.params, s.stretch);
  CavityRun out;
  out.run.report = c.solver->solve_steady(s.max_iterations, s.relative_drop);
  out.profiles = cavity_centrelines(c);
  out.run.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace hibmpm::verification
