// Steady viscous flows with analytic solutions: circular Couette flow on the
// curvilinear annulus grid (spatial order) and body-force driven plane
// Poiseuille flow (accuracy at 32 points across). The runs are
// fluid/verification.hpp's, shared with tests/fluid.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "fluid/verification.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

bool is_root(MPI_Comm comm) { return mpi_rank(comm) == 0; }

// Inner cylinder r = 1 rotating with Omega = 1, outer r = 2 fixed, Re = Omega r1^2 / nu = 10.
ValidationResult run_couette(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const std::vector<int> nr = full ? std::vector<int>{17, 33, 65} : std::vector<int>{9, 17, 33};
  std::vector<double> h, l2, mx;
  std::string log;
  int unconverged = 0;
  for (int n : nr) {
    vf::CouetteSetup s;
    s.nr = n;
    s.ntheta = 3 * (n - 1);
    const vf::SteadyRun run = vf::couette_run(ctx.comm, s);
    h.push_back((s.r2 - s.r1) / (n - 1));
    l2.push_back(run.error.l2);
    mx.push_back(run.error.max);
    unconverged += run.report.converged ? 0 : 1;
    log += fmt::format("{}x{}x4: L2 error {:.4e}, max error {:.4e}, {} pseudo iterations{}, {:.1f} s. ", n, s.ntheta,
                       run.error.l2, run.error.max, run.report.pseudo_iterations,
                       run.report.converged ? "" : " (NOT converged)", run.wall_seconds);
  }
  const std::string grid =
      fmt::format("annulus {}x{}, {}x{}, {}x{} (x4 axial)", nr[0], 3 * (nr[0] - 1), nr[1], 3 * (nr[1] - 1), nr[2],
                  3 * (nr[2] - 1));
  r.rows.push_back({"order", vf::fitted_order(h, l2), 2.0, 1.8, Sense::at_least, grid});
  r.rows.push_back({"order_max_norm", vf::fitted_order(h, mx), 2.0, std::nullopt, Sense::at_least, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  if (is_root(ctx.comm)) {
    const auto csv = ctx.dir / "convergence.csv", png = ctx.dir / "convergence.png";
    std::ofstream f(csv);
    f << "h_r,L2 velocity error,max velocity error\n";
    for (std::size_t i = 0; i < h.size(); ++i) f << fmt::format("{:.10g},{:.10g},{:.10g}\n", h[i], l2[i], mx[i]);
    f.close();
    if (run_plot_script("plot_convergence.py", {csv.string(), png.string(), "circular Couette flow (annulus)"}))
      r.plots.push_back("convergence.png");
  }
  r.notes = "Circular Couette flow between r1 = 1 (rotating, Omega = 1, moving-wall condition with the centripetal "
            "dp/dn) and r2 = 2 (fixed), Re = 10, periodic axis with 4 nodes, n_theta = 3 (n_r - 1) so the cells "
            "keep their shape. Exact u_theta = A r + B/r; the run starts from the exact field and pseudo-iterates "
            "to ||R_v/V|| < 1e-9, so the error is the discretisation error of the steady discrete solution; order "
            "= least-squares slope of the L2 velocity error over the three grids. " +
            log;
  return r;
}

ValidationResult run_poiseuille(const ValidationContext& ctx) {
  ValidationResult r;
  const vf::PoiseuilleSetup s;  // 32 nodes across, Re = 10, u_max = 1 (quick and full alike: it is cheap)
  const vf::PoiseuilleRun run = vf::poiseuille_run(ctx.comm, s);
  const std::string grid = fmt::format("4x{}x4, periodic x and z", s.ny);
  r.rows.push_back({"max_rel_err", run.run.error.max / s.umax, 0.0, 1e-3, Sense::at_most, grid});
  r.rows.push_back({"converged", run.run.report.converged ? 1.0 : 0.0, 1.0, 1.0, Sense::at_least, grid});
  if (is_root(ctx.comm)) {
    const auto csv = ctx.dir / "profile.csv", ref = ctx.dir / "exact.csv", png = ctx.dir / "profile.png";
    std::ofstream f(csv), e(ref);
    f << "y,hibmpm u\n";
    e << "y,exact 4 y (1 - y)\n";
    for (std::size_t i = 0; i < run.y.size(); ++i) {
      f << fmt::format("{:.10g},{:.10g}\n", run.y[i], run.u[i]);
      e << fmt::format("{:.10g},{:.10g}\n", run.y[i], 4.0 * s.umax * run.y[i] * (1.0 - run.y[i]));
    }
    f.close();
    e.close();
    if (run_plot_script("plot_profiles.py", {png.string(), "plane Poiseuille flow, 32 nodes across", "--panel",
                                             csv.string(), "--ref", ref.string(), "--ylabel", "u / u_max",
                                             "--vertical"}))
      r.plots.push_back("profile.png");
  }
  r.notes = fmt::format(
      "Plane channel y in [0,1] between no-slip walls, periodic in x and z (4 nodes each), driven by the body force "
      "f_x = 8 u_max / Re (Re = {}), started from rest and pseudo-iterated to ||R_v/V|| < 1e-9 ({} pseudo "
      "iterations, {:.1f} s). The exact parabola u = 4 u_max y (1 - y) is reproduced by the second-order central "
      "viscous flux to round-off, so this case checks the wall closure, the body force and the steady convergence "
      "rather than an order of accuracy.",
      s.re, run.run.report.pseudo_iterations, run.run.wall_seconds);
  return r;
}

const bool registered_couette = register_validation(
    {"couette_polar",
     "Circular Couette flow between rotating cylinders on the curvilinear annulus grid against the analytic "
     "solution: spatial order.",
     run_couette});
const bool registered_poiseuille = register_validation(
    {"poiseuille", "Body-force driven plane Poiseuille flow in a periodic channel, 32 nodes across.", run_poiseuille});

}  // namespace
}  // namespace hibmpm
