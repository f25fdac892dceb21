// Capsule validation: the initially spherical neo-Hookean capsule in simple shear of the paper's
// Section 5.4, run from the shipped case through `hibmpm run` (two-sided membrane, MPM shell,
// coupled), its Taylor parameter D(t) against Doddi & Bagchi (2008) and Ramanujan & Pozrikidis
// (1998) in ../shared/reference/capsule_shear.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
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

ValidationResult run_capsule(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const double gamma = 75.0;  // shear rate of cases/capsule_G0.05.toml (1/s)
  // Quick: the shipped case (d/h 10, walls at 3 a) to gamma t = 4. Full: d/h 20, walls at 4 a,
  // 5120 triangles, to gamma t = 8, half the time step (the explicit coupling's limit scales with
  // the membrane mass over the load's response distance, about h / 2).
  const double end = full ? 8.0 : 4.0;
  std::vector<std::string> overrides = {fmt::format("time.end={:.6g}", end / gamma)};
  if (full)
    overrides.insert(overrides.end(), {"grid.nodes=[80,81,80]", "grid.lo=[-13.2e-6,-13.2e-6,-13.2e-6]",
                                       "grid.hi=[13.2e-6,13.2e-6,13.2e-6]", "boundary.ymin.velocity=[-9.9e-4,0.0,0.0]",
                                       "boundary.ymax.velocity=[9.9e-4,0.0,0.0]", "body[0].triangles=5120",
                                       "solver.beta=40000.0", "time.dt=3.3333e-4"});
  const ShippedRun run = run_shipped_case(ctx, "capsule_G0.05.toml", overrides);
  const auto sim =
      read_csv_columns(run.dir / "series.csv", {"time", "capsule.D", "capsule.angle_deg", "capsule.volume_change"});
  Curve computed;
  for (std::size_t n = 0; n < sim[0].size(); ++n)
    computed.t.push_back(gamma * sim[0][n]), computed.D.push_back(sim[1][n]);
  const double t_end = computed.t.empty() ? 0.0 : computed.t.back();
  // The steady value: the mean over the last unit of gamma t (the references are flat there).
  const double D = mean_over(computed, t_end - 1.0, t_end);
  const Curve db = reference_curve("DoddiBagchi2008_D_vs_t_G0.05_sparse.csv");
  const Curve rp = reference_curve("RamanujanPozrikidis1998_D_vs_t_G0.05.csv");
  const double D_db = mean_over(db, 3.0, 1e9), D_rp = mean_over(rp, 3.0, 1e9);
  double drift = 0.0, angle = 0.0;
  int in_window = 0;
  for (std::size_t n = 0; n < sim[0].size(); ++n) {
    drift = std::max(drift, std::fabs(sim[3][n]));
    if (computed.t[n] >= t_end - 1.0) angle += sim[2][n], ++in_window;
  }
  angle /= std::max(in_window, 1);
  const std::string grid = fmt::format(
      "{}, gamma t = {:.2f}, {} steps, {:.0f} s wall",
      full ? "80x81x80 (d/h 20, walls at 4 a), 5120 triangles" : "40x31x30 (d/h 10, walls at 3 a), 1280 triangles",
      t_end, computed.t.size(), run.wall_seconds);
  r.rows.push_back({"D_steady_rel_err", std::fabs(D / D_db - 1.0), 0.0, full ? 0.06 : 0.15, Sense::at_most, grid});
  r.rows.push_back({"D_steady", D, D_db, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"D_vs_Ramanujan_Pozrikidis", std::fabs(D / D_rp - 1.0), 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"inclination_deg", angle, std::nullopt, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"volume_drift", drift, 0.0, std::nullopt, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto out = ctx.dir / "taylor_D.csv", ref = ctx.dir / "doddi_bagchi.csv";
    std::ofstream c(out);
    c << "gamma t,hibmpm\n";
    for (std::size_t n = 0; n < computed.t.size(); ++n)
      c << fmt::format("{:.6g},{:.8g}\n", computed.t[n], computed.D[n]);
    std::ofstream x(ref);
    x << "gamma t,Doddi & Bagchi (2008)\n";
    for (std::size_t n = 0; n < db.t.size(); ++n) x << fmt::format("{:.6g},{:.8g}\n", db.t[n], db.D[n]);
    c.close(), x.close();
    if (run_plot_script("plot_profiles.py",
                        {(ctx.dir / "taylor_D.png").string(), "Capsule in shear, G = 0.05", "--panel", out.string(),
                         "--ref", ref.string(), "--ylabel", "Taylor parameter D"}))
      r.plots.push_back("taylor_D.png");
  }
  r.notes = fmt::format(
      "Neo-Hookean capsule (E h = 6e-6 N/m, a = 3.3 um, mu = 1.2e-3 Pa s, shear rate 75/s: G = 0.0495) in the "
      "simple shear of two walls, periodic in x and z, the same fluid inside (cases/capsule_G0.05.toml; capsule "
      "Reynolds number raised to 0.05 through the density, membrane mass rho_s h0 = 40 rho_f a), explicit coupling, "
      "vertex loads from the discrete momentum balance. D = (L - B) / (L + B) of the equivalent ellipsoid in the "
      "shear plane, its mean over the last unit of gamma t against the late-time mean of Doddi & Bagchi (2008, "
      "{:.3f}); Ramanujan & Pozrikidis (1998) give {:.3f}. Quick bound 15 %, full 6 %. {}",
      D_db, D_rp, run.failure.empty() ? "" : "The run stopped: " + run.failure);
  return r;
}

const bool registered_capsule = register_validation(
    {"capsule_G0.05",
     "Initially spherical neo-Hookean capsule in simple shear at G = 0.05 (paper Section 5.4): steady Taylor "
     "parameter against Doddi & Bagchi (2008) and Ramanujan & Pozrikidis (1998).",
     run_capsule});

}  // namespace
}  // namespace hibmpm
