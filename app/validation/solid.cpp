// Validation of the solid module (issue 5) on the shared set-ups of src/solid/verification.cpp:
// inflating_sphere (paper §5.1, Fig. 7), bar_vibration, free_body, rigid_vs_stiff; and the same
// sphere inflated through the coupled code, inflating_sphere_fsi (cases/inflating_sphere_fsi.toml).
// The solid is replicated on every rank, so every rank computes and rank 0 writes.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "grid/petsc.hpp"
#include "solid/verification.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

using Sense = ValidationRow::Sense;

bool is_root(const ValidationContext& ctx) { return mpi_rank(ctx.comm) == 0; }

// ---- inflating_sphere ------------------------------------------------------------------------

double max_lambda_error(const InflationRun& r) {
  double e = 0;
  for (const auto& p : r.points) e = std::max(e, std::abs(p.lambda - p.lambda_exact) / p.lambda_exact);
  return e;
}

double max_strain_error(const InflationRun& r) {
  double e = 0;
  for (const auto& p : r.points) e = std::max(e, std::abs(p.lambda - p.lambda_exact) / (p.lambda_exact - 1));
  return e;
}

void write_inflation_csv(const std::filesystem::path& path, const InflationRun& r, double scale) {
  std::ofstream csv(path);
  csv << "pressure,lambda\n";
  for (const auto& p : r.points) csv << fmt::format("{},{}\n", p.pressure * scale, p.lambda);
}

// The analytic p(lambda) up to lambda_max, scaled like the plotted points.
void write_analytic_inflation_csv(const std::filesystem::path& path, const InflationSetup& setup, double lambda_max,
                                  double scale) {
  std::ofstream csv(path);
  csv << "pressure,lambda\n";
  for (int i = 0; i <= 200; ++i) {
    const double l = 1.0 + (lambda_max - 1.0) * i / 200.0;
    csv << fmt::format("{},{}\n", balloon_pressure(setup.law, setup.r0, l) * scale, l);
  }
}

ValidationResult run_inflation(const ValidationContext& ctx) {
  const bool full = ctx.mode == ValidationMode::full;
  std::vector<double> lambdas;
  if (full)
    for (int i = 1; i <= 20; ++i) lambdas.push_back(1.0 + 0.05 * i);
  else
    lambdas = {1.1, 1.3, 1.6};
  const InflationSetup setup;
  const int freqs[3] = {4, 7, 14};  // 320, 980, 3920 triangles (the paper's 350, 1026, 3782)
  std::vector<InflationRun> runs;
  for (int f : freqs) runs.push_back(inflate_sphere(f, MembraneModel::Triangles, lambdas, setup));
  const InflationRun edge = inflate_sphere(freqs[2], MembraneModel::Edges, lambdas, setup);

  ValidationResult r;
  const char* names[3] = {"err_coarse", "err_mid", "err_fine"};
  double prev = 0;
  bool all_converged = true;
  for (int k = 0; k < 3; ++k) {
    const double e = max_lambda_error(runs[k]);
    const std::string grid = fmt::format("{} triangles, {} pressures", runs[k].triangles, lambdas.size());
    // "Each smaller than the last": the bound of a row is the previous row's value (and 0.01 at the finest).
    if (k == 0) r.rows.push_back({names[k], e, 0.0, std::nullopt, Sense::at_most, grid});
    else r.rows.push_back({names[k], e, 0.0, k == 2 ? std::min(prev, 0.01) : prev, Sense::at_most, grid});
    prev = e;
    for (const auto& p : runs[k].points) all_converged = all_converged && p.converged;
  }
  r.rows.push_back({"edge_err_fine", max_lambda_error(edge), 0.0, std::nullopt, Sense::at_most,
                    fmt::format("{} triangles, edge model", edge.triangles)});
  r.rows.push_back({"strain_err_fine", max_strain_error(runs[2]), 0.0, std::nullopt, Sense::at_most,
                    fmt::format("{} triangles, error of lambda - 1", runs[2].triangles)});

  if (is_root(ctx)) {
    const double scale = setup.r0 / setup.law.h0;  // plot p r0 / h0 like the analytic formula
    write_analytic_inflation_csv(ctx.dir / "analytic.csv", setup, lambdas.back() * 1.02, scale);
    std::vector<std::string> args = {(ctx.dir / "pressure_stretch.png").string(), (ctx.dir / "analytic.csv").string()};
    for (const auto& run : runs) {
      const auto path = ctx.dir / fmt::format("triangles_{}.csv", run.triangles);
      write_inflation_csv(path, run, scale);
      args.push_back(fmt::format("{} triangles={}", run.triangles, path.string()));
    }
    const auto epath = ctx.dir / fmt::format("edge_{}.csv", edge.triangles);
    write_inflation_csv(epath, edge, scale);
    args.push_back(fmt::format("{} triangles, edge model={}", edge.triangles, epath.string()));
    if (run_plot_script("plot_inflation.py", args)) r.plots.push_back("pressure_stretch.png");
  }
  r.notes = fmt::format(
      "Closed Mooney-Rivlin membrane (constant-strain triangles, NUMERICS §3.4 Resolution B), r0 = {}, h0 = {}, "
      "C1 = {}, C2 = {} (standard convention W = C1 (I1 - 3) + C2 (I2 - 3); the paper's c1 = 20, c2 = 10), inflated "
      "quasi-statically: the pressure of the analytic curve p = 4 (h0/r0)(1/l - 1/l^7)(C1 + C2 l^2) at each target "
      "stretch is applied and relaxed with local damping {} until max |v| < {:g} of the membrane wave speed. err = "
      "max over the pressures of |l - l_exact| / l_exact, l = mean vertex radius / r0 (icosphere meshes of 320, 980, "
      "3920 triangles stand for the paper's 350, 1026, 3782). The bound of err_mid is err_coarse and that of err_fine "
      "min(err_mid, 0.01), so a pass means monotone convergence. strain_err_fine is the stricter error of l - 1. "
      "edge_err_fine: the paper's edge-tension model with cotangent widths (Resolution A) on the finest mesh. "
      "Wall times: {:.1f} s, {:.1f} s, {:.1f} s, edge {:.1f} s.{}",
      setup.r0, setup.law.h0, setup.law.c1, setup.law.c2, setup.damping, setup.vtol, runs[0].seconds, runs[1].seconds,
      runs[2].seconds, edge.seconds,
      all_converged ? "" : " Some pressure levels did not reach the velocity tolerance within the step cap.");
  return r;
}

// ---- inflating_sphere_fsi --------------------------------------------------------------------

// The stretch of the analytic curve at pressure p (bisection: p(lambda) rises monotonically for
// C2 / C1 = 0.5 up to lambda = 3; NUMERICS §3.4).
double analytic_stretch(const InflationSetup& setup, double p) {
  double lo = 1.0, hi = 3.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (balloon_pressure(setup.law, setup.r0, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ValidationResult run_inflation_fsi(const ValidationContext& ctx) {
  const bool full = ctx.mode == ValidationMode::full;
  // Quick: the shipped case (33^3 nodes on [-3, 3]^3, d/h 10.7 at rest, 17 at lambda 1.6). Full: to
  // lambda 2.05 over 53.5 s, 49^3 nodes (d/h 16 at rest, 32 at the end), the pressures of the MPM
  // row. The targets stay inside the ramp: its end stops the membrane with a jolt.
  std::vector<double> lambdas;
  std::vector<std::string> overrides;
  const double ramp = full ? 53.5 : 33.5;  // s: 2 s of smooth onset, then dr/dt = 0.02 m/s
  if (full) {
    for (int i = 1; i <= 20; ++i) lambdas.push_back(1.0 + 0.05 * i);
    overrides = {"grid.nodes=[49,49,49]", "body[0].load.volume_stretch=2.05",
                 fmt::format("body[0].load.ramp_time={}", ramp), "time.end=56.0"};
  } else {
    lambdas = {1.1, 1.3, 1.6};
  }
  const InflationSetup setup;  // the law, r0 and h0 of cases/inflating_sphere_fsi.toml
  const ShippedRun run = run_shipped_case(ctx, "inflating_sphere_fsi.toml", overrides);
  const auto sim = read_csv_columns(run.dir / "series.csv",
                                    {"time", "balloon.stretch", "balloon.pressure_jump", "balloon.volume_change",
                                     "balloon.D", "pseudo_iterations"});
  // At each target stretch, the jump interpolated between the two rows around it (the ramp is
  // quasi-static: the membrane's inertia and the fluid's viscous stresses are part of the jump).
  double err = 0.0, perr = 0.0, drift = 0.0, asphericity = 0.0;
  int found = 0;
  for (double l : lambdas)
    for (std::size_t n = 1; n < sim[0].size(); ++n)
      if (sim[1][n - 1] < l && sim[1][n] >= l) {
        const double w = (l - sim[1][n - 1]) / (sim[1][n] - sim[1][n - 1]);
        const double p = (1.0 - w) * sim[2][n - 1] + w * sim[2][n];
        err = std::max(err, std::fabs(l / analytic_stretch(setup, p) - 1.0));
        perr = std::max(perr, std::fabs(p / balloon_pressure(setup.law, setup.r0, l) - 1.0));
        ++found;
        break;
      }
  for (std::size_t n = 0; n < sim[0].size(); ++n) {
    drift = std::max(drift, std::fabs(sim[3][n]));
    asphericity = std::max(asphericity, std::fabs(sim[4][n]));
  }
  if (found < int(lambdas.size())) err = perr = std::numeric_limits<double>::infinity();  // the ramp fell short
  ValidationResult r;
  const std::string grid =
      fmt::format("{} nodes, 3920 triangles, {} pressures, {} steps, {:.0f} s wall", full ? "49^3" : "33^3",
                  lambdas.size(), sim[0].size(), run.wall_seconds);
  r.rows.push_back({"err_fine", err, 0.0, 0.02, Sense::at_most, grid});
  r.rows.push_back({"pressure_err", perr, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"max_D", asphericity, 0.0, std::nullopt, Sense::at_most, grid + ", Taylor D in the xy plane"});
  r.rows.push_back({"volume_drift", drift, 0.0, std::nullopt, Sense::at_most, grid});
  if (is_root(ctx)) {
    const double scale = setup.r0 / setup.law.h0;
    write_analytic_inflation_csv(ctx.dir / "analytic.csv", setup, lambdas.back() * 1.02, scale);
    const auto path = ctx.dir / "coupled.csv";
    {
      std::ofstream csv(path);
      csv << "pressure,lambda\n";
      // The ramp without its 2 s onset, where the membrane's artificial mass takes m d2r/dt2 (up
      // to 0.6 Pa), and without the hold after it.
      for (std::size_t n = 0; n < sim[0].size(); ++n)
        if (sim[0][n] >= 2.0 && sim[0][n] <= ramp) csv << fmt::format("{},{}\n", sim[2][n] * scale, sim[1][n]);
    }
    if (run_plot_script(
            "plot_inflation.py",
            {(ctx.dir / "pressure_stretch.png").string(), (ctx.dir / "analytic.csv").string(),
             fmt::format("coupled, 3920 triangles, after the onset to the end of the ramp={}", path.string())}))
      r.plots.push_back("pressure_stretch.png");
  }
  r.notes = fmt::format(
      "The Mooney-Rivlin sphere of inflating_sphere (r0 = {}, h0 = {}, C1 = {}, C2 = {}) with fluid inside and "
      "outside (rho = 1, mu = 0.01, open faces), two-sided IB, MPM membrane loaded by the fluid's momentum "
      "exchange, explicit coupling. The fluid inside is pumped in uniformly: the enclosed volume follows "
      "lambda(t)^3 V0, lambda ramped at dr/dt = 0.02 m/s after a smooth 2 s onset, and the pressure jump the membrane "
      "carries "
      "(the volume constraint's interior pressure plus the fluid loads' uniform part) is read where the mean "
      "vertex radius reaches each target stretch. err_fine = max |lambda / lambda_exact(p) - 1| with lambda_exact "
      "from the analytic curve at the measured jump, as the MPM row's err_fine; pressure_err = max |p / p(lambda) - "
      "1|. max_D: the largest Taylor deformation in the xy plane over the run (0 for a sphere). {}",
      setup.r0, setup.law.h0, setup.law.c1, setup.law.c2, run.failure.empty() ? "" : "The run stopped: " + run.failure);
  return r;
}

// ---- bar_vibration ---------------------------------------------------------------------------

ValidationResult run_bar(const ValidationContext& ctx) {
  const bool full = ctx.mode == ValidationMode::full;
  const BarSetup setup{.cells = full ? 80 : 40, .flip = 1.0, .periods = 10};
  const BarResult b = bar_vibration(setup);
  ValidationResult r;
  const std::string grid = fmt::format("{} cells along the bar, {} points, {} steps", setup.cells, b.points, b.steps);
  r.rows.push_back({"period_rel_err", std::abs(b.period / b.period_exact - 1), 0.0, 0.01, Sense::at_most, grid});
  r.rows.push_back({"energy_drift", b.energy_drift, 0.0, 0.02, Sense::at_most, grid + ", 10 periods"});
  if (is_root(ctx)) {
    const auto csv = ctx.dir / "displacement.csv";
    std::ofstream out(csv);
    out << "time,end separation change,total energy change\n";
    for (std::size_t i = 0; i < b.t.size(); ++i)
      out << fmt::format("{},{},{}\n", b.t[i], b.displacement[i], b.energy[i] - b.energy.front());
    out.close();
    if (run_plot_script("plot_series.py", {csv.string(), (ctx.dir / "displacement.png").string(), "time",
                                           "end separation change"}))
      r.plots.push_back("displacement.png");
  }
  r.notes = fmt::format(
      "Free-free bar [0, 1] x [0, 2h]^2 along x, E = rho = 1, nu = 0 (neo-Hookean, mu = 1/2, k = 1/3, so the bar "
      "speed sqrt(E/rho) is also the P-wave speed), 2 points per cell and direction, pure FLIP, trilinear "
      "shape functions, MUSL strain update, dt = 0.2 h / c. Started in the first mode v = 1e-4 c cos(pi x); the "
      "period is twice the mean spacing of the zero crossings of the end separation change, against 2L/c = {}; "
      "measured {:.6f}. energy_drift = max over 10 periods of |E(t) - E0| / E0 (kinetic + strain). Run time {:.1f} s.",
      b.period_exact, b.period, b.seconds);
  return r;
}

// ---- free_body -------------------------------------------------------------------------------

ValidationResult run_free_body(const ValidationContext& ctx) {
  const bool full = ctx.mode == ValidationMode::full;
  const FreeBodySetup setup{.transfer = Transfer::Apic, .flip = 1.0, .mass_cutoff = 0.0, .steps = 1000,
                            .frequency = full ? 7 : 4, .h = full ? 0.1 : 0.125};
  const FreeBodyResult f = free_body(setup);
  const FreeBodyResult flip = free_body({.transfer = Transfer::FlipPic, .flip = 1.0, .mass_cutoff = 0.0,
                                         .steps = setup.steps, .frequency = setup.frequency, .h = setup.h});
  ValidationResult r;
  const std::string grid = fmt::format("sphere R = 0.5, {} points, h = {}, {} steps, APIC", f.points, setup.h, setup.steps);
  r.rows.push_back({"momentum_err", std::max(f.dP, f.dL), 0.0, 1e-10, Sense::at_most, grid});
  r.rows.push_back({"linear_momentum_err", f.dP, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"angular_momentum_err", f.dL, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"flip_angular_momentum_err", flip.dL, 0.0, std::nullopt, Sense::at_most,
                    "same body, pure FLIP transfer"});
  r.notes = fmt::format(
      "Neo-Hookean sphere (E = 10, nu = 0.3, rho = 1) translating with V = (0.3, 0.1, -0.05) and spinning with "
      "omega = (0.2, -0.3, 1.0), no external force, no mass cut-off. momentum_err = max of the relative changes of "
      "the linear momentum and of the angular momentum about the origin (APIC: including the affine part "
      "sum m eps:B^T) over {} steps. For comparison, pure FLIP conserves the linear momentum ({:.1e}) but not the "
      "angular momentum ({:.1e}). Total-energy change with APIC {:+.2e}. Run time {:.1f} s.",
      setup.steps, flip.dP, flip.dL, f.dE, f.seconds + flip.seconds);
  return r;
}

// ---- rigid_vs_stiff --------------------------------------------------------------------------

ValidationResult run_rigid_vs_stiff(const ValidationContext& ctx) {
  const bool full = ctx.mode == ValidationMode::full;
  DragSetup setup;
  if (!full) setup.frequency = 4, setup.h = 0.125, setup.end = 0.6;
  const DragResult d = rigid_vs_stiff(setup);
  ValidationResult r;
  const std::string grid = fmt::format("{} triangles, MPM h = {}, {} points, {} MPM steps", 20 * setup.frequency * setup.frequency,
                                       setup.h, d.mpm_points, d.mpm_steps);
  r.rows.push_back({"max_rel_diff", d.max_rel_diff, 0.0, 0.01, Sense::at_most, grid});
  r.rows.push_back({"max_strain", d.max_strain, 0.0, 1e-3, Sense::at_most, "interior material points"});
  r.rows.push_back({"max_strain_surface", d.max_strain_surface, 0.0, std::nullopt, Sense::at_most,
                    "surface material points"});
  if (is_root(ctx)) {
    const auto csv = ctx.dir / "trajectory.csv";
    std::ofstream out(csv);
    out << "time,rigid x,rigid z,mpm x,mpm z\n";
    for (std::size_t i = 0; i < d.t.size(); ++i)
      out << fmt::format("{},{},{},{},{}\n", d.t[i], d.rigid[i].x(), d.rigid[i].z(), d.mpm[i].x(), d.mpm[i].z());
    out.close();
    if (run_plot_script("plot_series.py",
                        {csv.string(), (ctx.dir / "trajectory.png").string(), "time", "rigid x", "mpm x", "rigid z", "mpm z"}))
      r.plots.push_back("trajectory.png");
  }
  r.notes = fmt::format(
      "Sphere R = {}, rho = {}, gravity (0, 0, -1), started with v = ({}, {}, {}), under the surface traction -c v "
      "(c = {}; per node -c A_s v_s, the same per-node forces for both bodies, evaluated at the start of each "
      "coupling step dt = {}) until t = {}. Rigid: 6-DOF Newton-Euler with the polyhedron's mass properties. MPM: "
      "neo-Hookean E = {:g}, nu = {} body of lattice points plus the surface vertices as points that carry the "
      "traction, APIC, no mass cut-off, sub-cycled at its stable step. max_rel_diff = max over t of the distance of "
      "the two centres of mass over the largest displacement of the rigid centre; max_strain = largest Frobenius "
      "norm of the Green-Lagrange strain of the interior points. The MPM mass differs from the polyhedron's by "
      "{:.1e}. Without initial spin: a spinning MPM body shows strains of a few 1e-3 (omega = 0.5) that do not shrink "
      "with the stiffness, i.e. rotation artefacts of the trilinear transfers, not elasticity. Run time {:.1f} s.",
      setup.radius, setup.density, setup.velocity.x(), setup.velocity.y(), setup.velocity.z(), setup.drag, setup.dt,
      setup.end, setup.young, setup.poisson, d.mass_rel_diff, d.seconds);
  return r;
}

const bool registered_inflation = register_validation(
    {"inflating_sphere", "Thin Mooney-Rivlin sphere under internal pressure against the analytic curve (paper §5.1, "
                         "Fig. 7).", run_inflation});
const bool registered_inflation_fsi = register_validation(
    {"inflating_sphere_fsi",
     "The Mooney-Rivlin sphere of inflating_sphere inflated through the coupled code: fluid pumped into it, fluid "
     "outside, pressure against the analytic curve.",
     run_inflation_fsi});
const bool registered_bar = register_validation(
    {"bar_vibration", "Axial first-mode vibration of a free-free elastic bar (MPM): period and energy drift.", run_bar});
const bool registered_free_body = register_validation(
    {"free_body", "Spinning, translating elastic body without external force: momentum conservation.", run_free_body});
const bool registered_rigid = register_validation(
    {"rigid_vs_stiff", "Sphere under gravity and linear surface drag: rigid-body option vs a stiff MPM body.",
     run_rigid_vs_stiff});

}  // namespace
}  // namespace hibmpm
