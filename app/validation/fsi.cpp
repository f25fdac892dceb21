// FSI validation: the settling sphere of ten Cate et al. (2002), experiments E1-E4, run from the
// shipped case files through `hibmpm run` (rigid body, strongly coupled), against the
// experimental u(t) in ../shared/reference/tencate2002; and the paper's falling soft sphere.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "grid/petsc.hpp"
#include "util/errors.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

using Sense = ValidationRow::Sense;

struct Experiment {
  int number;
  const char* re;  // as in the reference file names
};

// u_sim at time t by linear interpolation of the run's series (u = 0 at release, t = 0).
double interpolate(const std::vector<double>& t, const std::vector<double>& u, double at) {
  if (at <= t.front()) return u.front() * at / t.front();
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  if (it == t.end()) return u.back();
  const std::size_t k = std::size_t(it - t.begin());
  const double w = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - w) * u[k - 1] + w * u[k];
}

ValidationResult run_tencate(const ValidationContext& ctx, const Experiment& e) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  // Full: the paper's uniform 1 mm grid. Quick: the shipped band grid coarsened to 2.3 mm (d/h 6.5) in the band.
  const ShippedRun run = run_shipped_case(
      ctx, fmt::format("tencate_E{}.toml", e.number),
      full ? std::vector<std::string>{"grid.nodes=[101,101,161]", "grid.stretch=[\"none\",\"none\",\"none\"]"}
           : std::vector<std::string>{"grid.nodes=[33,33,69]", "body[0].triangles=1000"});
  const auto sim = read_csv_columns(run.dir / "series.csv", {"time", "sphere.vz", "coupling_iterations"});
  const auto exp = read_csv_columns(
      shared_reference("tencate2002") / fmt::format("tencate2002_E{}_Re{}_exp_velocity.csv", e.number, e.re),
      {"t_s", "u_m_per_s"});
  const std::vector<double>&t = sim[0], &u = sim[1];
  const double u_max_sim = -*std::min_element(u.begin(), u.end());
  const double u_max_exp = -*std::min_element(exp[1].begin(), exp[1].end());
  double sq = 0.0;
  int covered = 0;
  for (std::size_t j = 0; j < exp[0].size(); ++j) {
    if (exp[0][j] > t.back()) continue;
    sq += std::pow(interpolate(t, u, exp[0][j]) - exp[1][j], 2);
    ++covered;
  }
  const double rms = covered > 0 ? std::sqrt(sq / covered) / u_max_exp : 1.0;
  double solves = 0.0;
  for (double v : sim[2]) solves += v;
  solves /= double(sim[2].size());
  const std::string grid = fmt::format("{}, {} steps, {:.2f} fluid solves per step, {:.0f} s wall",
                                       full ? "101x101x161 uniform (d/h 15)" : "33x33x69 band (2.3 mm: d/h 6.5)",
                                       t.size(), solves, run.wall_seconds);
  r.rows.push_back(
      {"terminal_rel_err", std::fabs(u_max_sim / u_max_exp - 1.0), 0.0, full ? 0.04 : 0.10, Sense::at_most, grid});
  r.rows.push_back({"rms_err", rms, 0.0, full ? 0.05 : 0.10, Sense::at_most, grid});
  r.rows.push_back({"u_max", u_max_sim, u_max_exp, std::nullopt, Sense::at_most, grid});
  r.rows.push_back(
      {"record_covered", double(covered) / double(exp[0].size()), 1.0, std::nullopt, Sense::at_least, grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto computed = ctx.dir / "velocity.csv", reference = ctx.dir / "experiment.csv";
    std::ofstream c(computed);
    c << "t (s),hibmpm\n";
    for (std::size_t n = 0; n < t.size(); ++n) c << fmt::format("{:.6g},{:.8g}\n", t[n], -u[n]);
    std::ofstream x(reference);
    x << "t (s),ten Cate et al. (2002)\n";
    for (std::size_t j = 0; j < exp[0].size(); ++j) x << fmt::format("{:.6g},{:.8g}\n", exp[0][j], -exp[1][j]);
    c.close(), x.close();
    if (run_plot_script(
            "plot_profiles.py",
            {(ctx.dir / "velocity.png").string(), fmt::format("ten Cate E{} (Re = {})", e.number, e.re), "--panel",
             computed.string(), "--ref", reference.string(), "--ylabel", "settling speed -u_z (m/s)"}))
      r.plots.push_back("velocity.png");
  }
  r.notes = fmt::format(
      "Nylon sphere d = 15 mm, rho_s = 1120 kg/m^3, released from rest 127.5 mm above the floor of a 100 x 100 x 160 "
      "mm tank of silicone oil (cases/tencate_E{}.toml), rigid body strongly coupled to the fluid (Aitken), force "
      "from the discrete momentum balance, net weight (rho_s - rho_f) V g. terminal_rel_err compares the largest "
      "settling speed with the experiment's, rms_err is the RMS difference of u(t) at the experimental times "
      "divided by the experimental maximum. Quick: the shipped band grid coarsened to 33x33x69 (2.3 mm in the band, "
      "d/h 6.5), bounds 10%. {}{}",
      e.number,
      covered < int(exp[0].size()) ? fmt::format("The run ended at t = {:.3f} s, before the record's end: the RMS "
                                                 "covers {} of {} points. ",
                                                 t.back(), covered, exp[0].size())
                                   : "",
      run.failure.empty() ? "" : "The run stopped: " + run.failure);
  return r;
}

const Experiment kExperiments[] = {{1, "1.5"}, {2, "4.1"}, {3, "11.6"}, {4, "31.9"}};

// ---- falling_soft_sphere ---------------------------------------------------------------------

// The paper's Section 5.3: the same sphere rigid and as a soft Mooney-Rivlin MPM solid, falling
// from rest in the open channel of cases/falling_soft_sphere.toml. Reported, no bound: the paper
// gives pictures, not numbers.
ValidationResult run_falling_soft_sphere(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  // Full: the paper's 71 x 71 x 141 grid, uniform (1.43 mm across, 1.14 mm along: d/h 10.5), and
  // its 7770 triangles, the MPM cell 1.5 mm (not finer than the fluid's); quick: the shipped case.
  std::vector<std::string> grid_keys;
  if (full)
    grid_keys = {"grid.nodes=[71,71,141]", "grid.stretch=[\"none\",\"none\",\"none\"]", "body[0].triangles=7770",
                 "body[0].mpm.cell_size=0.0015"};
  std::vector<std::string> rigid_keys = grid_keys;
  rigid_keys.push_back("body[0].model=\"rigid\"");
  const ShippedRun soft = run_shipped_case(ctx, "falling_soft_sphere.toml", grid_keys, "soft");
  const ShippedRun rigid = run_shipped_case(ctx, "falling_soft_sphere.toml", rigid_keys, "rigid");
  const auto s = read_csv_columns(soft.dir / "series.csv", {"time", "sphere.vz", "sphere.a1", "sphere.a3",
                                                            "sphere.volume_change", "coupling_iterations", "sphere.D"});
  const auto g = read_csv_columns(rigid.dir / "series.csv", {"time", "sphere.vz", "coupling_iterations"});
  const double u_soft = -*std::min_element(s[1].begin(), s[1].end());
  const double u_rigid = -*std::min_element(g[1].begin(), g[1].end());
  double drift = 0.0, max_aspect = 0.0, solves = 0.0;
  for (std::size_t n = 0; n < s[0].size(); ++n) {
    drift = std::max(drift, std::fabs(s[4][n]));
    max_aspect = std::max(max_aspect, s[2][n] / s[3][n]);
    solves += s[5][n] / double(s[0].size());
  }
  const std::string grid =
      fmt::format("{}, soft: {} steps, {:.2f} fluid solves per step, {:.0f} s wall; rigid: {} steps, {:.0f} s wall",
                  full ? "71x71x141 uniform (d/h 10.5), 7770 triangles, MPM cell 1.5 mm"
                       : "33x33x69 band (2.3 mm: d/h 6.5), 1000 triangles, MPM cell 2.5 mm",
                  s[0].size(), solves, soft.wall_seconds, g[0].size(), rigid.wall_seconds);
  r.rows.push_back({"aspect_ratio", s[2].back() / s[3].back(), 1.0, std::nullopt, Sense::at_most,
                    grid + ", at the end, largest over smallest semi-axis"});
  r.rows.push_back({"max_aspect_ratio", max_aspect, 1.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"u_max_soft", u_soft, std::nullopt, std::nullopt, Sense::at_most, grid + ", m/s"});
  r.rows.push_back({"u_max_rigid", u_rigid, std::nullopt, std::nullopt, Sense::at_most, grid + ", m/s"});
  r.rows.push_back({"settling_ratio", u_soft / u_rigid, 1.0, std::nullopt, Sense::at_most,
                    grid + ", largest settling speed soft / rigid"});
  r.rows.push_back({"volume_drift", drift, 0.0, std::nullopt, Sense::at_most, grid + ", max |V / V0 - 1| soft"});
  if (mpi_rank(ctx.comm) == 0) {
    const auto speeds = ctx.dir / "settling.csv";
    {
      std::ofstream c(speeds);
      c << "t (s),soft,rigid\n";
      for (std::size_t n = 0; n < std::min(s[0].size(), g[0].size()); ++n)
        c << fmt::format("{:.6g},{:.8g},{:.8g}\n", s[0][n], -s[1][n], -g[1][n]);
    }
    if (run_plot_script("plot_profiles.py", {(ctx.dir / "settling.png").string(), "Falling sphere, soft and rigid",
                                             "--panel", speeds.string(), "--ylabel", "settling speed -u_z (m/s)"}))
      r.plots.push_back("settling.png");
    // The soft sphere's section in the x-z plane at the start, half way and at the end.
    if (run_plot_script("plot_shapes.py", {(ctx.dir / "shapes.png").string(), "Soft sphere, section y = centroid",
                                           (soft.dir / "surface.pvd").string(), "--body", "sphere"}))
      r.plots.push_back("shapes.png");
  }
  r.notes = fmt::format(
      "The ten Cate sphere (d = 15 mm, rho_s = 1120 kg/m^3) in the E4 fluid (rho = 960 kg/m^3, mu = 0.058 Pa s) "
      "falling from rest in a 100 x 100 x 160 mm channel open on all sides (cases/falling_soft_sphere.toml), "
      "strongly coupled (Aitken on the vertex loads, tolerance 1e-3), once as a rigid body and once as a "
      "compressible Mooney-Rivlin MPM solid with the paper's c1 = 20, c2 = 10 read as Pa (C1 = 40 Pa, C2 = 20 Pa "
      "in the standard convention, mu0 = 120 Pa, bulk modulus 100 mu0), net weight as a body force. The paper "
      "shows the soft sphere's shape and streamlines, no numbers: every row is reported. aspect_ratio: largest "
      "over smallest semi-axis of the equivalent ellipsoid; settling_ratio: the largest settling speeds, soft over "
      "rigid. {}{}",
      soft.failure.empty() ? "" : "The soft run stopped: " + soft.failure + " ",
      rigid.failure.empty() ? "" : "The rigid run stopped: " + rigid.failure);
  return r;
}

const bool registered_tencate = [] {
  for (const Experiment& e : kExperiments)
    register_validation(
        {fmt::format("tencate_E{}", e.number),
         fmt::format("Sphere settling in a closed tank at Re = {}, ten Cate et al. (2002) experiment E{}: "
                     "maximum speed and u(t) against the experimental record.",
                     e.re, e.number),
         [e](const ValidationContext& ctx) { return run_tencate(ctx, e); }});
  register_validation({"falling_soft_sphere",
                       "Rigid and soft Mooney-Rivlin sphere falling in an open channel (paper Section 5.3): the soft "
                       "sphere's aspect ratio, the settling speeds.",
                       run_falling_soft_sphere});
  return true;
}();

}  // namespace
}  // namespace hibmpm
