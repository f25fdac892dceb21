// Taylor-Green vortex at Re = 1600 (HiOCFD workshop case C3.5): the peak of
// the kinetic-energy dissipation rate -dE_k/dt and its time against the
// 512^3 pseudo-spectral reference, read at run time from the shared
// reference folder. Reported only: a second-order scheme on 64^3 does not
// resolve the dissipation peak, and the row says by how much.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fluid/verification.hpp"
#include "util/progress.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

struct Reference {
  std::vector<double> t, dissipation;
  double peak = 0.0, peak_time = 0.0;
  std::string error;
};

// Columns t, E_k, -dE_k/dt, enstrophy; '#' lines are comments.
Reference read_reference(const std::filesystem::path& path) {
  Reference ref;
  std::ifstream in(path);
  if (!in) {
    ref.error = fmt::format("cannot open {}", path.string());
    return ref;
  }
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t, e, d;
    if (!(ss >> t >> e >> d)) continue;
    ref.t.push_back(t);
    ref.dissipation.push_back(d);
    if (d > ref.peak) {
      ref.peak = d;
      ref.peak_time = t;
    }
  }
  if (ref.t.empty()) ref.error = fmt::format("{}: no data rows", path.string());
  return ref;
}

ValidationResult run_re1600(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  vf::TaylorGreen3dSetup s;
  s.n = full ? 64 : 32;
  s.dt = full ? 0.05 : 0.1;
  s.t_end = full ? 14.0 : 12.0;
  const auto path = shared_reference("taylor_green_Re1600") / "TGV_Re1600_spectral512_vanRees2011.gdiag";
  const Reference ref = read_reference(path);
  Progress bar(mpi_rank(ctx.comm) == 0, "step");
  const vf::TaylorGreen3dRun run = vf::taylor_green_3d_run(ctx.comm, s, [&](int step, int steps) {
    bar.update(step, step * s.dt, double(step) / steps, "");
  });
  bar.finish();
  const std::string grid = fmt::format("{0}^3 periodic, dt = {1}", s.n, s.dt);
  const bool have = ref.error.empty();
  r.rows.push_back({"peak_dissipation_rel_err", have ? std::fabs(run.peak_dissipation - ref.peak) / ref.peak : NAN,
                    0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"peak_dissipation", run.peak_dissipation, have ? std::optional(ref.peak) : std::nullopt,
                    std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"peak_time", run.peak_time, have ? std::optional(ref.peak_time) : std::nullopt, std::nullopt,
                    Sense::at_most, grid});
  r.rows.push_back({"unconverged_steps", double(run.unconverged_steps), 0.0, std::nullopt, Sense::at_most, grid});
  const double steps = std::max<double>(1.0, double(run.dissipation.size()));
  r.rows.push_back({"pseudo_iterations_per_step", run.pseudo_iterations / steps, std::nullopt, std::nullopt,
                    Sense::at_most, grid});
  r.rows.push_back({"wall_s_per_step", run.wall_seconds / steps, std::nullopt, std::nullopt, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0) {
    {
      std::ofstream f(ctx.dir / "dissipation.csv");
      f << "t,hibmpm " << s.n << "^3\n";
      for (std::size_t i = 0; i < run.t_mid.size(); ++i) f << fmt::format("{:.6g},{:.10g}\n", run.t_mid[i], run.dissipation[i]);
    }
    if (have) {
      std::ofstream f(ctx.dir / "reference.csv");
      f << "t,spectral 512^3 (HiOCFD C3.5)\n";
      for (std::size_t i = 0; i < ref.t.size(); i += 20) f << fmt::format("{:.6g},{:.10g}\n", ref.t[i], ref.dissipation[i]);
    }
    std::vector<std::string> args{(ctx.dir / "dissipation.png").string(), "Taylor-Green Re = 1600: -dE/dt",
                                  "--panel", (ctx.dir / "dissipation.csv").string()};
    if (have) args.insert(args.end(), {"--ref", (ctx.dir / "reference.csv").string()});
    args.insert(args.end(), {"--ylabel", "-dE_k/dt"});
    if (run_plot_script("plot_profiles.py", args)) r.plots.push_back("dissipation.png");
  }
  r.notes = fmt::format(
      "Triply periodic box [0, 2pi)^3, {0}^3 nodes, u = sin x cos y cos z, v = -cos x sin y cos z, w = 0, "
      "p = (cos 2x + cos 2y)(cos 2z + 2)/16, Re = 1600, BDF2 with dt = {1} to t = {2}, JST dissipation in "
      "continuity only (eps4 = 1/32; 1/64 in momentum as well moves the 32^3 peak from t = 9.1 to 6.7), FAS "
      "multigrid in pseudo time, beta = {3}. "
      "-dE_k/dt from differences of the volume-averaged kinetic energy between steps; the peak is the parabola "
      "through the largest sample and its neighbours. hibmpm: peak {4:.5f} at t = {5:.2f}; reference "
      "(512^3 pseudo-spectral, {6}): {7:.5f} at t = {8:.2f}. {9} pseudo iterations in all, {10} unconverged "
      "steps, {11:.0f} s. A second-order scheme on this grid under-resolves the small scales of the peak. The "
      "first sample carries the start-up transient of the BDF1 step.",
      s.n, s.dt, s.t_end, s.beta, run.peak_dissipation, run.peak_time, have ? path.string() : ref.error, ref.peak,
      ref.peak_time, run.pseudo_iterations, run.unconverged_steps, run.wall_seconds);
  return r;
}

const bool registered = register_validation(
    {"tgv_re1600",
     "Taylor-Green vortex at Re = 1600: peak kinetic-energy dissipation rate against the 512^3 spectral reference "
     "(reported).",
     run_re1600});

}  // namespace
}  // namespace hibmpm
