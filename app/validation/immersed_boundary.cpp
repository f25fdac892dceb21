// Immersed-boundary validation: circular Couette flow between two immersed cylinders on a
// Cartesian grid (spatial order of the sharp-interface reconstruction coupled to the flow
// solver). The runs are ib/verification.hpp's, shared with tests/ib.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "ib/verification.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

ValidationResult run_couette_ib(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const std::vector<int> ns = full ? std::vector<int>{49, 73, 97} : std::vector<int>{33, 49, 65};
  std::vector<double> h, l2, mx, torque_err;
  std::string log;
  int unconverged = 0;
  vf::CouetteIbSetup s;
  for (int n : ns) {
    s.n = n;
    const vf::CouetteIbRun run = vf::couette_ib_run(ctx.comm, s);
    h.push_back(run.h);
    l2.push_back(run.run.error.l2);
    mx.push_back(run.run.error.max);
    torque_err.push_back(std::fabs(run.torque / run.torque_exact - 1.0));
    unconverged += run.run.report.converged ? 0 : 1;
    log += fmt::format(
        "{0}x{0}x4 (h = {1:.4g}): L2 error {2:.4e}, max error {3:.4e}, torque {4:.5f} (exact {5:.5f}), {6} IB nodes "
        "({7} with an all-fluid host cell), {8} pseudo iterations{9}, {10:.1f} s. ",
        n, run.h, run.run.error.l2, run.run.error.max, run.torque, run.torque_exact, run.stats.ib_nodes,
        run.stats.all_fluid, run.run.report.pseudo_iterations, run.run.report.converged ? "" : " (NOT converged)",
        run.run.wall_seconds);
  }
  const std::string grid = fmt::format("Cartesian {0}x{0}, {1}x{1}, {2}x{2} (x4 periodic axial)", ns[0], ns[1], ns[2]);
  r.rows.push_back({"order", vf::fitted_order(h, l2), 2.0, 1.5, Sense::at_least, grid});
  r.rows.push_back({"order_max_norm", vf::fitted_order(h, mx), 2.0, std::nullopt, Sense::at_least, grid});
  r.rows.push_back({"torque_rel_err_finest", torque_err.back(), 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto csv = ctx.dir / "convergence.csv", png = ctx.dir / "convergence.png";
    std::ofstream f(csv);
    f << "h,L2 velocity error,max velocity error\n";
    for (std::size_t i = 0; i < h.size(); ++i) f << fmt::format("{:.10g},{:.10g},{:.10g}\n", h[i], l2[i], mx[i]);
    f.close();
    if (run_plot_script("plot_convergence.py", {csv.string(), png.string(), "circular Couette flow, immersed cylinders"}))
      r.plots.push_back("convergence.png");
  }
  r.notes = fmt::format(
      "Circular Couette flow between two immersed cylinders on a Cartesian grid over [-{0}, {0}]^2: inner r1 = {1} "
      "rotating with Omega = {2} (a closed faceted cylinder), outer r2 = {3} fixed (a thick tube whose outer wall lies "
      "outside the domain, so every node beyond r2 is solid), Re = {4}, periodic axis with 4 nodes, both bodies "
      "longer than the period. IB nodes: linear interpolation along the normal between the body velocity at the "
      "closest surface point and a probe point whose host cell is interpolated trilinearly; pressure from dp/dn = "
      "-a.n (centripetal acceleration of the rotating body). The run starts from the exact field and pseudo-iterates "
      "to ||R_v/V|| < 1e-9; the error is taken over the fluid and IB nodes; order = least-squares slope of the L2 "
      "velocity error. The torque on the inner cylinder (probe method, NUMERICS §2.11) is reported against the "
      "exact -4 pi B / Re per unit length. ",
      s.half_width, s.r1, s.omega, s.r2, s.re) + log;
  return r;
}

const bool registered_couette_ib = register_validation(
    {"couette_ib",
     "Circular Couette flow between two immersed cylinders (inner rotating, outer fixed) on a Cartesian grid "
     "against the analytic solution: spatial order of the IB reconstruction.",
     run_couette_ib});

}  // namespace
}  // namespace hibmpm
