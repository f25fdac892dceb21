// Immersed-boundary validation: circular Couette flow between two immersed cylinders on a
// Cartesian grid (spatial order of the sharp-interface reconstruction coupled to the flow
// solver), steady flow past a sphere at Re = 100 (drag, wake length), a sphere rotating in
// Stokes flow (torque) and Stokes flow through a periodic array of spheres (drag). The runs are
// ib/verification.hpp's, shared with tests/ib.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "ib/verification.hpp"
#include "util/progress.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

// One error against h/d into convergence.csv and convergence.png (root rank).
void plot_error_convergence(const ValidationContext& ctx, ValidationResult& r, const std::string& column,
                            const std::vector<double>& h, const std::vector<double>& err, const std::string& title) {
  if (mpi_rank(ctx.comm) != 0) return;
  const auto csv = ctx.dir / "convergence.csv", png = ctx.dir / "convergence.png";
  std::ofstream f(csv);
  f << "h/d," << column << "\n";
  for (std::size_t i = 0; i < h.size(); ++i) f << fmt::format("{:.10g},{:.10g}\n", h[i], err[i]);
  f.close();
  if (run_plot_script("plot_convergence.py", {csv.string(), png.string(), title})) r.plots.push_back("convergence.png");
}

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
        "{0}x{0}x4 (h = {1:.4g}): L2 error {2:.4e}, max error {3:.4e}, torque {4:.5f} (surface probes {5:.5f}, exact "
        "{6:.5f}), {7} IB nodes ({8} with an all-fluid host cell), {9} pseudo iterations{10}, {11:.1f} s. ",
        n, run.h, run.run.error.l2, run.run.error.max, run.torque, run.torque_surface, run.torque_exact,
        run.stats.ib_nodes, run.stats.all_fluid, run.run.report.pseudo_iterations,
        run.run.report.converged ? "" : " (NOT converged)", run.run.wall_seconds);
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
  r.notes =
      fmt::format(
          "Circular Couette flow between two immersed cylinders on a Cartesian grid over [-{0}, {0}]^2: inner r1 = {1} "
          "rotating with Omega = {2} (a closed faceted cylinder), outer r2 = {3} fixed (a thick tube whose outer wall "
          "lies "
          "outside the domain, so every node beyond r2 is solid), Re = {4}, periodic axis with 4 nodes, both bodies "
          "longer than the period. IB nodes: linear interpolation along the normal between the body velocity at the "
          "closest surface point and a probe point whose host cell is interpolated trilinearly; pressure from dp/dn = "
          "-a.n (centripetal acceleration of the rotating body). The run starts from the exact field and "
          "pseudo-iterates "
          "to ||R_v/V|| < 1e-9; the error is taken over the fluid and IB nodes; order = least-squares slope of the L2 "
          "velocity error. The torque on the inner cylinder (the discrete momentum balance of its IB and solid nodes, "
          "the torque hibmpm reports; the probe-method tractions of NUMERICS §2.11 beside it) is reported against the "
          "exact -4 pi B / Re per unit length. ",
          s.half_width, s.r1, s.omega, s.r2, s.re) +
      log;
  return r;
}

const bool registered_couette_ib = register_validation(
    {"couette_ib",
     "Circular Couette flow between two immersed cylinders (inner rotating, outer fixed) on a Cartesian grid "
     "against the analytic solution: spatial order of the IB reconstruction.",
     run_couette_ib});

std::string sphere_grid(const vf::SphereFlowRun& run) {
  return fmt::format("{}x{}x{} band-stretched, h = d/{:.1f} near the sphere, {} triangles", run.nodes[0], run.nodes[1],
                     run.nodes[2], 1.0 / run.h, run.triangles);
}

std::string sphere_log(const vf::SphereFlowRun& run) {
  const StepReport& rep = run.run.report;
  return fmt::format("{}: {} IB nodes ({} fallback, {} linear only), tractions on {} of {} triangles, {} multigrid cycles, residual "
                     "drop {:.1e}, div {:.1e}{}, {:.0f} s. ",
                     sphere_grid(run), run.stats.ib_nodes, run.stats.fallback, run.stats.linear_only,
                     run.traction.located, run.triangles,
                     rep.pseudo_iterations,
                     rep.residual / rep.residual0, rep.divergence, rep.converged ? "" : " (NOT converged)",
                     run.run.wall_seconds);
}

ValidationResult run_sphere_re100(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const std::vector<int> ppd = full ? std::vector<int>{16, 24, 32} : std::vector<int>{12};
  constexpr double kCd = 1.087, kWake = 0.88;  // Johnson & Patel (1999), Re = 100
  std::vector<vf::SphereFlowRun> runs;
  std::string log;
  int unconverged = 0;
  vf::SphereFlowSetup s;
  // The linear IB profile (the paper's) makes the body too draggy at these resolutions (control-box
  // Cd 1.39, L/d 1.22 on d/h = 12.7); the quadratic profile with the nearer probe gives 1.06 / 0.96, the
  // curved one 1.09 / 0.97.
  s.reconstruction = vf::case_file_reconstruction();
  for (int n : ppd) {
    s.points_per_diameter = n;
    runs.push_back(vf::sphere_flow_run(ctx.comm, s));
    const auto& run = runs.back();
    unconverged += run.run.report.converged ? 0 : 1;
    log += fmt::format(
               "Cd = {:.4f} (surface probes {:.4f}, their pressure part {:.4f}; probes at 0.75 h and 1.5 h "
               "{:.4f}; domain momentum balance {:.4f}, control box {:.4f}, outflow/inflow volume flux - 1 = "
               "{:.1e}), L/d = {:.3f} on ",
               run.cd_ib_balance, run.cd, run.cd_pressure, run.cd_near_probe, run.cd_momentum, run.cd_control_box,
               run.volume_flux_imbalance, run.recirculation_length) +
           sphere_log(run);
  }
  const auto& fine = runs.back();
  const std::string grid = sphere_grid(fine);
  r.rows.push_back(
      {"cd_rel_err", std::fabs(fine.cd_ib_balance / kCd - 1.0), 0.0, full ? 0.03 : 0.06, Sense::at_most, grid});
  r.rows.push_back({"recirc_rel_err", std::fabs(fine.recirculation_length / kWake - 1.0), 0.0, full ? 0.05 : 0.10,
                    Sense::at_most, grid});
  r.rows.push_back({"cd", fine.cd_ib_balance, kCd, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"cd_control_box", fine.cd_control_box, kCd, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"cd_domain_balance", fine.cd_momentum, kCd, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"cd_surface_probes", fine.cd, kCd, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"recirculation_length", fine.recirculation_length, kWake, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto axis_csv = ctx.dir / "wake_axis.csv";
    std::ofstream f(axis_csv);
    f << "x/d";
    std::vector<std::string> axis_args{axis_csv.string(), (ctx.dir / "wake_axis.png").string(), "x/d"};
    for (const auto& run : runs) {
      axis_args.push_back(fmt::format("u/U (d/h = {:.1f})", 1.0 / run.h));
      f << "," << axis_args.back();
    }
    f << "\n";
    for (std::size_t m = 0; m < fine.axis_x.size(); ++m) {
      if (fine.axis_x[m] < 0.5 || fine.axis_x[m] > 4.0) continue;
      f << fmt::format("{:.8g}", fine.axis_x[m]);
      for (const auto& run : runs) f << fmt::format(",{:.8g}", vf::interpolate_cubic(run.axis_x, run.axis_u, fine.axis_x[m]));
      f << "\n";
    }
    f.close();
    if (run_plot_script("plot_series.py", axis_args)) r.plots.push_back("wake_axis.png");
    const auto plane_csv = ctx.dir / "wake_plane.csv";
    std::ofstream w(plane_csv);
    w << "x/d,y/d,u/U,v/U\n";
    for (std::size_t j = 0; j < fine.plane_y.size(); ++j)
      for (std::size_t i = 0; i < fine.plane_x.size(); ++i) {
        const std::size_t o = j * fine.plane_x.size() + i;
        w << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g}\n", fine.plane_x[i], fine.plane_y[j], fine.plane_u[o],
                         fine.plane_v[o]);
      }
    w.close();
    if (run_plot_script(
            "plot_streamlines.py",
            {plane_csv.string(), (ctx.dir / "wake_streamlines.png").string(),
             fmt::format("sphere at Re = 100, mid-plane z = 0 (red: u = 0), L/d = {1:.3f} (Johnson & Patel {2})\n{0}",
                         sphere_grid(fine), fine.recirculation_length, kWake)}))
      r.plots.push_back("wake_streamlines.png");
    if (runs.size() > 1) {
      const auto cd_csv = ctx.dir / "cd_convergence.csv";
      std::ofstream c(cd_csv);
      c << "h/d,Cd (momentum balance),Cd (control box),Cd (surface probes),Johnson & Patel\n";
      for (const auto& run : runs)
        c << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{}\n", run.h, run.cd_ib_balance, run.cd_control_box, run.cd, kCd);
      c.close();
      if (run_plot_script("plot_series.py",
                          {cd_csv.string(), (ctx.dir / "cd_convergence.png").string(), "h/d", "Cd (momentum balance)",
                           "Cd (control box)", "Cd (surface probes)", "Johnson & Patel"}))
        r.plots.push_back("cd_convergence.png");
    }
  }
  r.notes =
      fmt::format(
          "Uniform stream U past a fixed sphere of diameter d at Re = U d / nu = 100: inflow at x = -{}d, "
          "zero-gradient "
          "outflow (p = 0) at x = {}d, slip walls at +-{}d; uniform spacing in the box [-{}d, {}d] x [-{}d, {}d]^2, "
          "spacing growing by about {:.0f}% per cell outside it at d/h = 16 (one map refined). IB velocity by the "
          "{} wall profile through the first fluid/IB host cell (NUMERICS §2.6, the case files' default). "
          "Steady FAS multigrid iterations (JST dissipation in momentum 1/64) from the uniform stream to a residual "
          "drop of {:.0e}. Cd = "
          "F_x / "
          "(rho U^2 pi d^2 / 8) from the discrete momentum balance of the sphere's IB and solid nodes (the force "
          "hibmpm reports, NUMERICS §2.11; the row); the balance of a box of grid planes 0.2 d off the sphere, of the "
          "whole domain and the probe-method surface tractions (which lose a large part of the drag at these "
          "resolutions) are reported beside it. L/d from the end of the reversed flow on "
          "the wake axis (linear zero crossing) to the rear of the sphere. Reference: Johnson & Patel (1999, JFM 378), "
          "Cd = {}, L/d = {}. Quick: one grid, looser bounds (6% and 10%). ",
          s.upstream, s.downstream, s.half_width, s.band_upstream, s.band_downstream, s.band_side, s.band_side,
          100.0 * s.growth, profile_name(s.reconstruction.profile), s.relative_drop, kCd, kWake) +
      log;
  return r;
}

ValidationResult run_rotating_sphere(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const std::vector<int> ppd = full ? std::vector<int>{16, 24, 32} : std::vector<int>{12, 16};
  std::vector<double> h, err;
  std::string log;
  int unconverged = 0;
  vf::SphereFlowSetup s;
  s.rotating = true;
  s.re = 0.1;
  s.reconstruction = vf::case_file_reconstruction();
  s.half_width = 5.0;
  vf::SphereFlowRun last;
  for (int n : ppd) {
    s.points_per_diameter = n;
    last = vf::sphere_flow_run(ctx.comm, s);
    unconverged += last.run.report.converged ? 0 : 1;
    h.push_back(last.h);
    err.push_back(std::fabs(last.torque / last.torque_exact - 1.0));
    log += fmt::format("torque {:.5f} (surface probes {:.5f}, exact {:.5f}) on ", last.torque, last.torque_surface,
                       last.torque_exact) +
           sphere_log(last);
  }
  const std::string grid = sphere_grid(last);
  r.rows.push_back({"torque_rel_err", err.back(), 0.0, full ? 0.03 : 0.06, Sense::at_most, grid});
  r.rows.push_back({"torque_order", vf::fitted_order(h, err), 1.0, std::nullopt, Sense::at_least, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  plot_error_convergence(ctx, r, "torque relative error", h, err, "rotating sphere, Stokes torque");
  r.notes =
      fmt::format(
          "Sphere of radius a rotating steadily about z in fluid at rest, Re = Omega a^2 / nu = {}, open faces "
          "(p = 0, zero normal velocity gradient) at +-{}d, where the swirl has decayed to {:.1e} Omega a (a "
          "concentric "
          "no-slip wall there would raise the torque by {:.1e}); uniform spacing within +-{}d of the centre. Steady "
          "FAS multigrid iterations from rest with beta = (nu / 2h)^2 to a residual drop of {:.0e} and a continuity "
          "residual below {:.0e}; torque from the discrete momentum balance of the sphere's IB and solid nodes (the "
          "torque hibmpm reports; the probe tractions beside it) against the Stokes value 8 pi mu Omega a^3. Quick: "
          "12 and 16 points per diameter, bound 6%. ",
          s.re, s.half_width, std::pow(0.5 / s.half_width, 2), 1.0 / (1.0 - std::pow(0.5 / s.half_width, 3)) - 1.0,
          s.band_side, s.relative_drop, s.tol_divergence) +
      log;
  return r;
}

ValidationResult run_stokes_array(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const std::vector<int> ppd = full ? std::vector<int>{16, 24, 32} : std::vector<int>{8, 12, 16};
  std::vector<double> h, err;
  std::string log;
  int unconverged = 0;
  double worst_balance = 0.0;
  vf::StokesArraySetup s;
  vf::StokesArrayRun last;
  for (int n : ppd) {
    s.points_per_diameter = n;
    last = vf::stokes_array_run(ctx.comm, s);
    unconverged += last.run.report.converged ? 0 : 1;
    h.push_back(last.h);
    err.push_back(std::fabs(last.k / last.k_exact - 1.0));  // the order of the error's size (its sign: K in the log)
    worst_balance = std::max(worst_balance, std::fabs(last.balance_over_driving - 1.0));
    log += fmt::format(
        "d/h {}: {}^3 nodes, {} triangles, K = {:.4f} (mean velocity {:.5f}), balance force / driving force - 1 = "
        "{:.1e}, {} pseudo iterations, {:.1f} s. ",
        n, last.nodes, last.triangles, last.k, last.mean_velocity, last.balance_over_driving - 1.0,
        last.run.report.pseudo_iterations, last.run.wall_seconds);
  }
  const std::string grid = fmt::format("{0}x{0}x{0}, d/h {1}, {2} triangles", last.nodes, ppd.back(), last.triangles);
  r.rows.push_back({"K_rel_err", std::fabs(err.back()), 0.0, full ? 0.03 : 0.06, Sense::at_most, grid});
  r.rows.push_back({"order", vf::fitted_order(h, err), 2.0, 1.5, Sense::at_least, grid});
  r.rows.push_back({"K", last.k, last.k_exact, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"balance_force_err", worst_balance, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  plot_error_convergence(ctx, r, "K relative error", h, err, "Stokes array, drag coefficient K");
  r.notes =
      fmt::format(
          "Sphere of diameter d at the centre of the fully periodic cube of side {} d (a simple cubic array, "
          "volume fraction c = {:.5f}), the fluid driven along x by a body force, Re = {} on the mean "
          "velocity; steady FAS multigrid iterations from rest with beta = (nu / 2h)^2, {} IB "
          "profile (the case files'). K = F / (6 pi mu a U), F the body force on the whole cell (it balances the mean "
          "pressure gradient of Zick & Homsy's set-up), U the mean velocity over the cell, against the "
          "series of Sangani & Acrivos (1982), K = {:.4f} (Zick & Homsy 1982, Table 2: 2.810 at c = 0.064). "
          "balance_force_err: the body's momentum-balance force against the body force on all the fluid. "
          "Quick: d/h 8, 12, 16, bound 6%. ",
          s.cell, last.concentration, s.re, profile_name(s.reconstruction.profile), last.k_exact) +
      log;
  return r;
}

ValidationResult run_translating_sphere(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  vf::TranslatingSphereSetup s;
  s.points_per_diameter = full ? 16 : 8;
  // As sphere_re100: with the linear profile the drag alternates by 15 % peak-to-peak as the body
  // crosses the grid on d/h = 8, with the quadratic one by 3 % (both on a drifting sub-cell phase,
  // docs/immersed-boundary.md).
  s.reconstruction = vf::case_file_reconstruction();
  if (!full) {  // per-step tolerances of the quick run: ~40 multigrid cycles per step instead of ~150
    s.tol_divergence = 1e-3;
    s.tol_update = 1e-4;
    s.max_cycles = 100;
  }
  // The reference: this code's fixed sphere at the same Re, resolution, IB options and cross-section.
  vf::SphereFlowSetup f;
  f.re = s.re;
  f.points_per_diameter = s.points_per_diameter;
  f.half_width = s.half_width;
  f.upstream = s.ahead;
  f.downstream = s.behind + s.travel;
  f.multigrid_levels = s.multigrid_levels;
  f.reconstruction = s.reconstruction;
  f.volume_flux_correction = s.volume_flux_correction;
  const vf::SphereFlowRun fixed = vf::sphere_flow_run(ctx.comm, f);
  Progress bar(mpi_rank(ctx.comm) == 0, "step");
  const vf::TranslatingSphereRun run = vf::translating_sphere_run(ctx.comm, s, [&](int step, int steps) {
    bar.update(step, step * s.travel / steps, double(step) / steps, "");
  });
  bar.finish();
  const std::string grid = fmt::format("{}x{}x{} band-stretched along the path, h = d/{:.1f}, {} triangles, dt = {:.4f} d/U",
                                       run.nodes[0], run.nodes[1], run.nodes[2], 1.0 / run.h, run.triangles, run.dt);
  // The rows judge the force hibmpm reports (the discrete momentum balance); the surface
  // tractions are reported beside it.
  r.rows.push_back({"cd_rel_err", std::fabs(run.cd_balance_mean / fixed.cd_ib_balance - 1.0), 0.0, full ? 0.05 : 0.08,
                    Sense::at_most, grid});
  r.rows.push_back({"force_oscillation", run.force_oscillation_balance, 0.0, full ? 0.05 : 0.08, Sense::at_most, grid});
  r.rows.push_back({"cd_moving", run.cd_balance_mean, fixed.cd_ib_balance, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"cd_fixed", fixed.cd_ib_balance, std::nullopt, std::nullopt, Sense::at_most, sphere_grid(fixed)});
  r.rows.push_back(
      {"cd_rel_err_surface", std::fabs(run.cd_mean / fixed.cd - 1.0), 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"force_oscillation_surface", run.force_oscillation, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"cd_fixed_domain_balance", fixed.cd_momentum, std::nullopt, std::nullopt, Sense::at_most,
                    sphere_grid(fixed)});
  r.rows.push_back({"unconverged_steps", double(run.unconverged_steps), 0.0, std::nullopt, Sense::at_most, grid});
  if (mpi_rank(ctx.comm) == 0) {
    const auto csv = ctx.dir / "force_history.csv", png = ctx.dir / "force_history.png";
    std::ofstream out(csv);
    out << "travel (d),Cd moving,Cd moving (surface tractions),Cd pressure part,Cd fixed sphere\n";
    for (std::size_t n = 0; n < run.t.size(); ++n)
      out << fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", run.t[n], run.cd_balance[n], run.cd[n],
                         run.cd_pressure[n], fixed.cd_ib_balance);
    out.close();
    if (run_plot_script("plot_series.py", {csv.string(), png.string(), "travel (d)", "Cd moving",
                                           "Cd moving (surface tractions)", "Cd pressure part", "Cd fixed sphere",
                                           "--ylim", "0", std::to_string(2.0 * fixed.cd_ib_balance)}))
      r.plots.push_back("force_history.png");
  }
  const double steps = std::max<double>(1.0, double(run.t.size()));
  r.notes = fmt::format(
      "Sphere of diameter d started impulsively at U along x through fluid at rest, Re = U d / nu = {}, for {} "
      "diameters; slip sides at +-{}d, fluid at rest {}d ahead of the end position, outflow {}d behind the start; "
      "uniform spacing along the whole path. Before every physical step the sphere is placed at its new position "
      "and the grid reclassified; nodes it uncovers are IB nodes in their first step (NUMERICS §2.9), solid nodes "
      "carry the body velocity; {} IB wall profile as in sphere_re100. dt = {:.4f} d/U (body CFL {}), BDF2, "
      "FAS multigrid in pseudo time (beta = {:.0f}). Drag "
      "after every step from the discrete momentum balance of the body's IB and solid nodes (NUMERICS §2.11; no "
      "momentum dissipation at this beta, docs/fsi.md); cd_rel_err compares its mean over the last 2 diameters "
      "with the same force on this code's fixed sphere at the same Re, resolution and cross-section (steady, inflow "
      "{}d upstream); force_oscillation = peak-to-peak Cd over the last 2 diameters / mean. The *_surface rows do "
      "the same with the probe-method surface tractions (mean {:.3f} moving, {:.3f} fixed; the fixed sphere's "
      "balance gives {:.3f}, its whole-domain balance {:.3f}). Fresh nodes {} (forced IB {}), dead nodes {}; {:.1f} "
      "multigrid cycles per step; IB update {:.2f} s per step; {:.0f} s in all (fixed sphere {:.0f} s). Quick: "
      "d/h = 8, bounds 8%. ",
      s.re, s.travel, s.half_width, s.ahead, s.behind, profile_name(s.reconstruction.profile), run.dt, s.body_cfl,
      run.beta, f.upstream, run.cd_mean, fixed.cd, fixed.cd_ib_balance, fixed.cd_momentum, run.fresh_nodes,
      run.fresh_forced, run.dead_nodes, run.pseudo_iterations / steps, run.wall_update / steps, run.wall_seconds,
      fixed.run.wall_seconds);
  return r;
}

const bool registered_translating_sphere = register_validation(
    {"translating_sphere",
     "Sphere moving at constant speed through fluid at rest at Re = 20: drag after 10 diameters against this "
     "code's fixed sphere, and the smoothness of the force history.",
     run_translating_sphere});

const bool registered_sphere_re100 = register_validation(
    {"sphere_re100",
     "Steady flow past a fixed sphere at Re = 100: drag coefficient and wake length against Johnson & Patel (1999).",
     run_sphere_re100});
const bool registered_stokes_array = register_validation(
    {"stokes_array",
     "Stokes flow through a simple cubic array of spheres: drag coefficient against Sangani & Acrivos (1982) and "
     "Zick & Homsy (1982).",
     run_stokes_array});
const bool registered_rotating_sphere = register_validation(
    {"rotating_sphere", "Sphere rotating in fluid at rest at Re = 0.1: torque against Stokes' 8 pi mu Omega a^3.",
     run_rotating_sphere});

}  // namespace
}  // namespace hibmpm
