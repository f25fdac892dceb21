// FSI validation: the settling sphere of ten Cate et al. (2002), experiments E1-E4, run from the
// shipped case files through `hibmpm run` (rigid body, strongly coupled), against the
// experimental u(t) in ../shared/reference/tencate2002.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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

const bool registered_tencate = [] {
  for (const Experiment& e : kExperiments)
    register_validation(
        {fmt::format("tencate_E{}", e.number),
         fmt::format("Sphere settling in a closed tank at Re = {}, ten Cate et al. (2002) experiment E{}: "
                     "maximum speed and u(t) against the experimental record.",
                     e.re, e.number),
         [e](const ValidationContext& ctx) { return run_tencate(ctx, e); }});
  return true;
}();

}  // namespace
}  // namespace hibmpm
