// Capsule validation: the initially spherical neo-Hookean capsule in simple shear of the paper's
// Section 5.4, run from the shipped case through `hibmpm run` (two-sided membrane, MPM shell,
// coupled), its Taylor parameter D(t) against Doddi & Bagchi (2008) and Ramanujan & Pozrikidis
// (1998) in ../shared/reference/capsule_shear.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <vector>

#include "grid/petsc.hpp"
#include "util/errors.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

using Sense = ValidationRow::Sense;

struct Curve {
  std::vector<double> t, D;  // sorted by t
};

Curve reference_curve(const std::string& file) {
  const auto c = read_csv_columns(shared_reference("capsule_shear") / file, {"t_nd", "D"});
  std::vector<std::size_t> order(c[0].size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c[0][a] < c[0][b]; });
  Curve out;
  for (std::size_t k : order) out.t.push_back(c[0][k]), out.D.push_back(c[1][k]);
  return out;
}

// Mean of D over gamma t in [from, to].
double mean_over(const Curve& c, double from, double to) {
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < c.t.size(); ++k)
    if (c.t[k] >= from && c.t[k] <= to) s += c.D[k], ++n;
  return n > 0 ? s / n : std::nan("");
}

constexpr double kShearRate = 75.0;                       // of cases/capsule_G*.toml (1/s)
constexpr double kViscousScale = 1.2e-3 * 75.0 * 3.3e-6;  // mu gamma a (N/m): E h = this / G

// A shipped capsule case and what its full row changes.
struct CapsuleSetup {
  std::string case_file;
  double end_quick, end_full;  // gamma t
  std::vector<std::string> full_overrides;
  std::string quick_grid, full_grid;
};

// G = 0.05 and the sweep. Quick: the shipped case (d/h 10, walls at 3 a) to gamma t = 4. Full: d/h 14
// and walls at 5 a (on d/h 10 they change D by 1.2 % from 4 a to 5 a, and about 0.7 % remain beyond),
// 2420 triangles, to gamma t = 6, the membrane twice as heavy (the explicit coupling's limit scales
// with the membrane mass over the load's response distance, about h / 2).
const CapsuleSetup kNearlySpherical{
    "capsule_G0.05.toml",
    4.0,
    6.0,
    {"grid.nodes=[56,71,56]", "grid.lo=[-13.2e-6,-16.5e-6,-13.2e-6]", "grid.hi=[13.2e-6,16.5e-6,13.2e-6]",
     "boundary.ymin.velocity=[-1.2375e-3,0.0,0.0]", "boundary.ymax.velocity=[1.2375e-3,0.0,0.0]",
     "body[0].triangles=2420", "body[0].density=5.876e7", "solver.beta=20000.0"},
    "40x31x30 (d/h 10, walls at 3 a), 1280 triangles",
    "56x71x56 (d/h 14, walls at 5 a), 2420 triangles"};

// G = 5 (cases/capsule_G5.toml): the capsule thins to 2.3 spacings at d/h 10, where the quick grid
// stops at gamma t = 1.75; the full row has d/h 15 with the full G = 0.05 row's triangles and beta,
// and the quick row's membrane mass. It stops at gamma t = 2.15, the last step under the
// pseudo-iteration cap, with the short semi-axis at 2.95 spacings (in a run to 3 the steps from
// 2.2 end at the cap and the surface folds in the step to 2.35).
const CapsuleSetup kStronglyDeformed{"capsule_G5.toml",
                                     1.75,
                                     2.15,
                                     {"grid.nodes=[90,46,45]", "body[0].triangles=2420", "solver.beta=20000.0"},
                                     "60x31x30 (d/h 10, walls at 3 a, period 12 a), 1280 triangles",
                                     "90x46x45 (d/h 15, walls at 3 a, period 12 a), 2420 triangles"};

struct CapsuleRun {
  Curve computed;                            // gamma t, D
  std::vector<double> angles;                // inclination (degrees) at the same times
  double D = 0.0, angle = 0.0, drift = 0.0;  // over the last unit of gamma t; largest |V / V0 - 1|
  ShippedRun run;
  std::string grid;
};

// A shipped capsule at capillary number G (the case's own if G = 0) into ctx.dir / subdir.
CapsuleRun run_capsule_at(const ValidationContext& ctx, const CapsuleSetup& setup, double G,
                          const std::string& subdir) {
  const bool full = ctx.mode == ValidationMode::full;
  const double end = full ? setup.end_full : setup.end_quick;
  std::vector<std::string> overrides = {fmt::format("time.end={:.6g}", end / kShearRate)};
  if (G > 0.0) overrides.push_back(fmt::format("body[0].material.surface_modulus={:.8g}", kViscousScale / G));
  if (full) overrides.insert(overrides.end(), setup.full_overrides.begin(), setup.full_overrides.end());
  CapsuleRun c;
  c.run = run_shipped_case(ctx, setup.case_file, overrides, subdir);
  const auto sim =
      read_csv_columns(c.run.dir / "series.csv", {"time", "capsule.D", "capsule.angle_deg", "capsule.volume_change"});
  for (std::size_t n = 0; n < sim[0].size(); ++n)
    c.computed.t.push_back(kShearRate * sim[0][n]), c.computed.D.push_back(sim[1][n]);
  c.angles = sim[2];
  const double t_end = c.computed.t.empty() ? 0.0 : c.computed.t.back();
  // The steady value: the mean over the last unit of gamma t (the references are flat there).
  c.D = mean_over(c.computed, t_end - 1.0, t_end);
  int in_window = 0;
  for (std::size_t n = 0; n < sim[0].size(); ++n) {
    c.drift = std::max(c.drift, std::fabs(sim[3][n]));
    if (c.computed.t[n] >= t_end - 1.0) c.angle += sim[2][n], ++in_window;
  }
  c.angle /= std::max(in_window, 1);
  c.grid = fmt::format("{}, gamma t = {:.2f}, {} steps, {:.0f} s wall", full ? setup.full_grid : setup.quick_grid,
                       t_end, c.computed.t.size(), c.run.wall_seconds);
  return c;
}

// Two-column csv of a curve for plot_profiles.py.
void write_curve(const std::filesystem::path& path, const std::string& label, const Curve& c) {
  std::ofstream f(path);
  f << "gamma t," << label << "\n";
  for (std::size_t n = 0; n < c.t.size(); ++n) f << fmt::format("{:.6g},{:.8g}\n", c.t[n], c.D[n]);
}

// The capsule's section in the shear plane (z = its centroid) at the start, half way and at the end.
bool plot_capsule_profiles(const ValidationContext& ctx, const CapsuleRun& c, const std::string& title) {
  return run_plot_script("plot_shapes.py",
                         {(ctx.dir / "profiles.png").string(), title + ", shear plane",
                          (c.run.dir / "surface.pvd").string(), "--normal", "z", "--unit", "um", "--time-scale",
                          fmt::format("{:g}", kShearRate), "--time-label", "shear rate t", "--time-unit", ""});
}

// The late-time value of Doddi & Bagchi (2008) at G: the mean of their record over gamma t >= 3.
Curve doddi_bagchi(double G) { return reference_curve(fmt::format("DoddiBagchi2008_D_vs_t_G{:g}_sparse.csv", G)); }

ValidationResult run_capsule(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const CapsuleRun c = run_capsule_at(ctx, kNearlySpherical, 0.0, "run");
  const Curve db = doddi_bagchi(0.05);
  const Curve rp = reference_curve("RamanujanPozrikidis1998_D_vs_t_G0.05.csv");
  const double D_db = mean_over(db, 3.0, 1e9), D_rp = mean_over(rp, 3.0, 1e9);
  r.rows.push_back({"D_steady_rel_err", std::fabs(c.D / D_db - 1.0), 0.0, full ? 0.06 : 0.15, Sense::at_most, c.grid});
  r.rows.push_back({"D_steady", c.D, D_db, std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back({"D_vs_Ramanujan_Pozrikidis", std::fabs(c.D / D_rp - 1.0), 0.0, std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back({"inclination_deg", c.angle, std::nullopt, std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back({"volume_drift", c.drift, 0.0, std::nullopt, Sense::at_most, c.grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto out = ctx.dir / "taylor_D.csv", ref = ctx.dir / "doddi_bagchi.csv";
    write_curve(out, "hibmpm", c.computed);
    write_curve(ref, "Doddi & Bagchi (2008)", db);
    if (run_plot_script("plot_profiles.py",
                        {(ctx.dir / "taylor_D.png").string(), "Capsule in shear, G = 0.05", "--panel", out.string(),
                         "--ref", ref.string(), "--ylabel", "Taylor parameter D"}))
      r.plots.push_back("taylor_D.png");
    if (plot_capsule_profiles(ctx, c, "Capsule at G = 0.05")) r.plots.push_back("profiles.png");
  }
  r.notes = fmt::format(
      "Neo-Hookean capsule (E h = 6e-6 N/m, a = 3.3 um, mu = 1.2e-3 Pa s, shear rate 75/s: G = 0.0495) in the "
      "simple shear of two walls, periodic in x and z, the same fluid inside (cases/capsule_G0.05.toml; capsule "
      "Reynolds number raised to 0.05 through the density, membrane mass rho_s h0 = 40 rho_f a), explicit coupling, "
      "vertex loads from the discrete momentum balance. D = (L - B) / (L + B) of the equivalent ellipsoid in the "
      "shear plane, its mean over the last unit of gamma t against the late-time mean of Doddi & Bagchi (2008, "
      "{:.3f}); Ramanujan & Pozrikidis (1998) give {:.3f}. Quick bound 15 %, full 6 %. {}",
      D_db, D_rp, c.run.failure.empty() ? "" : "The run stopped: " + c.run.failure);
  return r;
}

// The same capsule at the other capillary numbers of Doddi & Bagchi's records.
ValidationResult run_capsule_sweep(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  double worst = 0.0;
  std::string failures, grid;
  std::vector<std::string> plot = {(ctx.dir / "taylor_D.png").string(), "Capsules in shear"};
  for (double G : {0.0125, 0.025, 0.1, 0.2}) {
    const std::string tag = fmt::format("G{:g}", G);
    const CapsuleRun c = run_capsule_at(ctx, kNearlySpherical, G, tag);
    const Curve db = doddi_bagchi(G);
    const double D_db = mean_over(db, 3.0, 1e9);
    const double err = std::fabs(c.D / D_db - 1.0);
    worst = std::max(worst, std::isfinite(err) ? err : std::numeric_limits<double>::infinity());
    r.rows.push_back({"D_" + tag, c.D, D_db, std::nullopt, Sense::at_most, c.grid});
    r.rows.push_back({"inclination_deg_" + tag, c.angle, std::nullopt, std::nullopt, Sense::at_most, c.grid});
    if (!c.run.failure.empty()) failures += fmt::format(" G = {:g}: {}", G, c.run.failure);
    grid = c.grid;
    if (mpi_rank(ctx.comm) == 0) {
      const auto out = ctx.dir / (tag + ".csv"), ref = ctx.dir / (tag + "_doddi_bagchi.csv");
      write_curve(out, "hibmpm", c.computed);
      write_curve(ref, "Doddi & Bagchi (2008)", db);
      plot.insert(plot.end(), {"--panel", out.string(), "--ref", ref.string(), "--ylabel", "Taylor parameter D",
                               "--title", fmt::format("G = {:g}", G)});
    }
  }
  r.rows.insert(r.rows.begin(), {"max_D_rel_err", worst, 0.0, full ? 0.08 : 0.25, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0 && run_plot_script("plot_profiles.py", plot)) r.plots.push_back("taylor_D.png");
  r.notes = fmt::format(
      "The capsule of capsule_G0.05 with E h = mu gamma a / G for G = 0.0125, 0.025, 0.1, 0.2, each against the "
      "mean of Doddi & Bagchi (2008) over gamma t >= 3; max_D_rel_err is the largest relative error of the four. "
      "The quick grid (d/h 10, walls at 3 a, period 8 a) under-resolves the long capsules: at G = 0.2 the short "
      "semi-axis is about 2.6 spacings and the long axis leaves less than 4 a to the periodic image, hence the "
      "quick bound of 25 % (full 8 %).{}",
      failures.empty() ? "" : " Runs stopped:" + failures);
  return r;
}

// The limit G -> infinity without membrane mass, at viscosity ratio 1: no interface force, so the
// shear u = gamma y e_x is undisturbed and the capsule is a material surface carried by it,
// x -> F x with F = I + s e_x e_y, s = gamma t. B = F F^T has the eigenvalues m +- r (m = 1 + s^2/2,
// r = s sqrt(1 + s^2/4), product 1), so the section's axes are sqrt(m +- r) and
// D = (m + r - 1) / (m + r + 1); the long axis is inclined at atan2(2, s) / 2 to the flow.
double passive_D(double s) {
  const double big = 1.0 + 0.5 * s * s + s * std::sqrt(1.0 + 0.25 * s * s);
  return (big - 1.0) / (big + 1.0);
}
double passive_inclination_deg(double s) {
  return 0.5 * std::atan2(2.0, s) * 180.0 / std::acos(-1.0);
}

// The capsule at G = 5 (paper Section 5.4, its Figure 15): no published record to compare with. D(t),
// the inclination and the shape are reported, beside the passive limit the capsule tends to as G grows.
ValidationResult run_capsule_G5(const ValidationContext& ctx) {
  ValidationResult r;
  const CapsuleRun c = run_capsule_at(ctx, kStronglyDeformed, 0.0, "run");
  const std::size_t n = c.computed.t.size();
  const double t_end = n > 0 ? c.computed.t.back() : 0.0;
  const double D_end = n > 0 ? c.computed.D.back() : std::nan("");
  const double angle_end = n > 0 ? c.angles.back() : std::nan("");
  r.rows.push_back({"D_end", D_end, passive_D(t_end), std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back({"D_max", n > 0 ? *std::max_element(c.computed.D.begin(), c.computed.D.end()) : std::nan(""),
                    std::nullopt, std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back(
      {"inclination_deg_end", angle_end, passive_inclination_deg(t_end), std::nullopt, Sense::at_most, c.grid});
  r.rows.push_back({"volume_drift", c.drift, 0.0, std::nullopt, Sense::at_most, c.grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto D = ctx.dir / "taylor_D.csv", angle = ctx.dir / "inclination.csv";
    const auto D_passive = ctx.dir / "passive_D.csv", angle_passive = ctx.dir / "passive_inclination.csv";
    write_curve(D, "hibmpm", c.computed);
    Curve inclination;  // where the shape has an axis: the angle of a sphere is arbitrary
    for (std::size_t k = 0; k < n; ++k)
      if (c.computed.D[k] > 1e-3) inclination.t.push_back(c.computed.t[k]), inclination.D.push_back(c.angles[k]);
    write_curve(angle, "hibmpm", inclination);
    Curve limit_D, limit_angle;
    for (double s = 0.1; s <= t_end + 1e-9; s += 0.1) {
      limit_D.t.push_back(s), limit_D.D.push_back(passive_D(s));
      limit_angle.t.push_back(s), limit_angle.D.push_back(passive_inclination_deg(s));
    }
    write_curve(D_passive, "passive limit (no stiffness or mass)", limit_D);
    write_curve(angle_passive, "passive limit (no stiffness or mass)", limit_angle);
    if (run_plot_script("plot_profiles.py",
                        {(ctx.dir / "taylor_D.png").string(), "Capsule in shear, G = 5", "--panel", D.string(), "--ref",
                         D_passive.string(), "--ylabel", "Taylor parameter D", "--panel", angle.string(), "--ref",
                         angle_passive.string(), "--ylabel", "inclination (degrees)"}))
      r.plots.push_back("taylor_D.png");
    if (plot_capsule_profiles(ctx, c, "Capsule at G = 5")) r.plots.push_back("profiles.png");
  }
  r.notes = fmt::format(
      "The capsule of capsule_G0.05 with E h = 6e-8 N/m (G = 4.95; the paper reaches it with a shear rate "
      "of 7500/s, which would also raise the capsule Reynolds number and the membrane's inertia 100-fold), in a "
      "period of 12 a (cases/capsule_G5.toml). The paper shows the shape (its Figure 15) and D(t) as a line "
      "without a reference: every row is reported. D_end and inclination_deg_end at the last step, D_max over "
      "the run; their references are the limit of a massless capsule without stiffness, a material surface "
      "carried by the undisturbed shear (at G = 5 the elastic tension is a few per cent of the viscous stress, "
      "so that is where the capsule tends). The membrane starts with the shear's velocity (start_with_flow): "
      "started at rest, its artificial mass would hold D back by a third at gamma t = 1.{}",
      c.run.failure.empty() ? "" : " The run stopped: " + c.run.failure);
  return r;
}

const bool registered_capsule = register_validation(
    {"capsule_G0.05",
     "Initially spherical neo-Hookean capsule in simple shear at G = 0.05 (paper Section 5.4): steady Taylor "
     "parameter against Doddi & Bagchi (2008) and Ramanujan & Pozrikidis (1998).",
     run_capsule});
const bool registered_capsule_sweep = register_validation(
    {"capsule_sweep",
     "The capsule in shear at G = 0.0125, 0.025, 0.1 and 0.2: steady Taylor parameters against Doddi & Bagchi "
     "(2008).",
     run_capsule_sweep});
const bool registered_capsule_G5 = register_validation(
    {"capsule_G5",
     "The capsule in shear at G = 5 (paper Section 5.4, Figure 15): Taylor parameter, inclination and the shape "
     "in the shear plane over time, reported.",
     run_capsule_G5});

}  // namespace
}  // namespace hibmpm
