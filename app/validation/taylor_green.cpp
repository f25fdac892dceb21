// Taylor-Green vortex validation (NUMERICS §1.2-1.6): spatial order on a
// uniform and on a smoothly non-orthogonal grid, temporal order of BDF2.
// The runs are fluid/verification.hpp's, shared with tests/fluid.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "fluid/verification.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

constexpr double kRe = 10.0, kDt = 0.05, kBeta = 100.0;
constexpr int kSteps = 4;
constexpr double kSkew = 0.25;

bool is_root(MPI_Comm comm) { return mpi_rank(comm) == 0; }

// h, L2 and max velocity error of three grids into CSV + PNG.
void convergence_plot(const ValidationContext& ctx, ValidationResult& r, const std::string& stem,
                      const std::string& xlabel, const std::vector<double>& h, const std::vector<double>& l2,
                      const std::vector<double>& mx, const std::string& title, const std::string& what) {
  if (!is_root(ctx.comm)) return;
  const auto csv = ctx.dir / (stem + ".csv"), png = ctx.dir / (stem + ".png");
  std::ofstream f(csv);
  f << fmt::format("{},L2 {},max {}\n", xlabel, what, what);
  for (std::size_t i = 0; i < h.size(); ++i) f << fmt::format("{:.10g},{:.10g},{:.10g}\n", h[i], l2[i], mx[i]);
  f.close();
  if (run_plot_script("plot_convergence.py", {csv.string(), png.string(), title})) r.plots.push_back(stem + ".png");
}

// Spatial order: 4 BDF2 steps of dt = 0.05 at Re = 10 from the exact levels
// t = 0 and -dt, on three grids (n = 16,32,64 quick; 32,64,128 full).
void space_study(const ValidationContext& ctx, ValidationResult& r, double skew, const std::string& label,
                 std::string& log) {
  const std::vector<int> ns = ctx.mode == ValidationMode::full ? std::vector<int>{32, 64, 128}
                                                              : std::vector<int>{16, 32, 64};
  std::vector<double> h, l2, mx;
  int unconverged = 0;
  for (int n : ns) {
    const vf::TaylorGreenRun run = vf::taylor_green_run(ctx.comm, {n, skew, kRe, kBeta, kDt, kSteps, true});
    h.push_back(2.0 * std::numbers::pi / n);
    l2.push_back(run.error.l2);
    mx.push_back(run.error.max);
    unconverged += run.unconverged_steps;
    log += fmt::format("n = {}: L2 error {:.4e}, max error {:.4e}, {} pseudo iterations in {} steps, {:.1f} s{}. ", n,
                       run.error.l2, run.error.max, run.pseudo_iterations, kSteps, run.wall_seconds,
                       run.converged ? "" : " (" + run.failure + ")");
  }
  const std::string grid = fmt::format("{0}x{0}x4, {1}x{1}x4, {2}x{2}x4{3}", ns[0], ns[1], ns[2],
                                       skew > 0 ? fmt::format(", skew {}", skew) : std::string());
  r.rows.push_back({"order_space", vf::fitted_order(h, l2), 2.0, 1.8, Sense::at_least, grid});
  r.rows.push_back({"order_space_max_norm", vf::fitted_order(h, mx), 2.0, std::nullopt, Sense::at_least, grid});
  r.rows.push_back({"l2_error_finest", l2.back(), std::nullopt, std::nullopt, Sense::at_most,
                    fmt::format("{0}x{0}x4", ns.back())});
  // The order only counts if every physical step was pseudo-converged.
  r.rows.push_back({"unconverged_steps_space", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  convergence_plot(ctx, r, "convergence", "h", h, l2, mx, "Taylor-Green " + label + ": velocity error",
                   "velocity error");
}

// Temporal order of BDF2 (BDF1 first step) on one grid: t_end = 0.8 at Re = 2
// with three steps dt, dt/2, dt/4; the order from the differences of
// successive solutions (the spatial error cancels):
// ||u_dt - u_dt/2|| / ||u_dt/2 - u_dt/4|| = 2^p.
void time_study(const ValidationContext& ctx, ValidationResult& r, std::string& log) {
  const bool full = ctx.mode == ValidationMode::full;
  const int n = full ? 32 : 24;
  const double re = 2.0, t_end = 0.8, beta = 50.0;
  const std::vector<double> dts = full ? std::vector<double>{0.1, 0.05, 0.025} : std::vector<double>{0.2, 0.1, 0.05};
  std::vector<vf::TaylorGreenRun> runs;
  int unconverged = 0;
  for (double dt : dts) {
    runs.push_back(vf::taylor_green_run(ctx.comm, {n, 0.0, re, beta, dt, int(std::lround(t_end / dt)), false}));
    unconverged += runs.back().unconverged_steps;
    log += fmt::format("dt = {}: error against the exact solution L2 {:.4e} (spatial part included), {} pseudo "
                       "iterations, {:.1f} s{}. ",
                       dt, runs.back().error.l2, runs.back().pseudo_iterations, runs.back().wall_seconds,
                       runs.back().converged ? "" : " (" + runs.back().failure + ")");
  }
  const vf::ErrorNorms d01 = vf::snapshot_difference(ctx.comm, runs[0].snapshot, runs[1].snapshot);
  const vf::ErrorNorms d12 = vf::snapshot_difference(ctx.comm, runs[1].snapshot, runs[2].snapshot);
  const double order = vf::observed_order(d01.l2, d12.l2);
  const std::string grid = fmt::format("{0}x{0}x4, dt = {1}, {2}, {3} to t = {4}", n, dts[0], dts[1], dts[2], t_end);
  r.rows.push_back({"order_time", order, 2.0, 1.8, Sense::at_least, grid});
  r.rows.push_back({"order_time_max_norm", vf::observed_order(d01.max, d12.max), 2.0, std::nullopt, Sense::at_least,
                    grid});
  r.rows.push_back({"unconverged_steps_time", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  log += fmt::format("Successive differences L2 {:.4e}, {:.4e}. ", d01.l2, d12.l2);
  convergence_plot(ctx, r, "time_convergence", "dt", {dts[0], dts[1]}, {d01.l2, d12.l2}, {d01.max, d12.max},
                   "Taylor-Green BDF2: |u(dt) - u(dt/2)|", "difference");
}

ValidationResult run_uniform(const ValidationContext& ctx) {
  ValidationResult r;
  std::string space, time;
  space_study(ctx, r, 0.0, "uniform grid", space);
  time_study(ctx, r, time);
  r.notes = "Decaying 2-D Taylor-Green vortex (u = sin x cos y F, v = -cos x sin y F, F = exp(-2t/Re)) in a triply "
            "periodic box [0,2pi]^2 x 4 nodes. Space: Re = 10, beta = 100, 4 BDF2 steps of dt = 0.05 started from "
            "the exact levels t = 0 and -dt; order = least-squares slope of the volume-weighted L2 velocity error "
            "over the three grids. " +
            space +
            "Time: Re = 2, beta = 50, BDF1 first step then BDF2, three step sizes to t = 0.8; order from the L2 "
            "differences of successive solutions, so the spatial error cancels (the plot shows the two "
            "differences against the larger dt of each pair). " +
            time + "Every physical step is pseudo-converged to ||R_v/V|| < 1e-10, ||div v|| < 1e-9.";
  return r;
}

ValidationResult run_curvilinear(const ValidationContext& ctx) {
  ValidationResult r;
  std::string space;
  space_study(ctx, r, kSkew, "non-orthogonal grid", space);
  r.notes = fmt::format(
      "The Taylor-Green set-up of tgv_uniform on the periodic grid x += {0} sin(X) sin(Y) (1, 0.5, 0) (X, Y the "
      "uniform coordinates in [0, 2pi]): smooth, non-orthogonal everywhere except on the lines sin X sin Y = 0, "
      "with every metric term g^rl non-zero; the same perturbation in physical units on every grid, so the grid "
      "converges to a smooth mapping. ",
      kSkew) + space;
  return r;
}

const bool registered_uniform = register_validation(
    {"tgv_uniform",
     "Taylor-Green vortex on a uniform periodic grid: second-order spatial accuracy and second-order BDF2 in time.",
     run_uniform});
const bool registered_curvilinear = register_validation(
    {"tgv_curvilinear", "Taylor-Green vortex on a smoothly perturbed non-orthogonal periodic grid: spatial order.",
     run_curvilinear});

}  // namespace
}  // namespace hibmpm
