// Lid-driven cubic cavity (steady): observed order of the centreline profiles
// at Re = 100 from three nested grids, and the centreline profiles at
// Re = 1000 against Albensoeder & Kuhlmann (2005), read at run time from the
// shared reference folder. The runs are fluid/verification.hpp's.
//
// Frame: cavity [0,1]^3, lid y = 1 moving with u = +1, spanwise z.
// A&K frame: cavity [-1/2,1/2]^3, lid x_AK = -1/2 moving with +1 along y_AK.
// Mapping (see the CSV headers): X = y_AK + 1/2, Y = 1/2 - x_AK, Z = z_AK + 1/2, so
//   Table 5, v_AK(x_AK) on y_AK = z_AK = 0  ->  u(Y) on X = Z = 1/2, Y = 1/2 - x_AK, u = v_AK;
//   Table 6, u_AK(y_AK) on x_AK = z_AK = 0  ->  v(X) on Y = Z = 1/2, X = y_AK + 1/2, v = -u_AK.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fluid/verification.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;
using Sense = ValidationRow::Sense;

bool is_root(MPI_Comm comm) { return mpi_rank(comm) == 0; }

std::string fixed(double v) { return fmt::format("{:.10g}", v); }

// --------------------------------------------------------------- Re = 100 ---

// Node values of a fine-grid profile at the nodes of the coarsest grid
// (nested grids: n_fine - 1 = 2^k (n_coarse - 1)).
std::vector<double> restrict_to(const std::vector<double>& fine, int n_coarse) {
  const int stride = int(fine.size() - 1) / (n_coarse - 1);
  std::vector<double> out;
  for (int i = 0; i < n_coarse; ++i) out.push_back(fine[std::size_t(i) * stride]);
  return out;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / double(a.size()));
}

double max_abs(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s = std::max(s, std::fabs(a[i] - b[i]));
  return s;
}

// Both centreline profiles, restricted to the coarsest grid, as one vector.
std::vector<double> profile_vector(const vf::CavityProfiles& p, int n_coarse) {
  std::vector<double> out = restrict_to(p.u, n_coarse);
  const std::vector<double> v = restrict_to(p.v, n_coarse);
  out.insert(out.end(), v.begin(), v.end());
  return out;
}

ValidationResult run_re100(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  // 9^3 is not in the asymptotic range (order 1.1 on 9-17-33 against 1.84 on 17-33-65).
  const std::vector<int> ns = full ? std::vector<int>{33, 65, 129} : std::vector<int>{17, 33, 65};
  std::vector<vf::CavityRun> runs;
  std::string log;
  int unconverged = 0;
  for (int n : ns) {
    vf::CavitySetup s;
    s.n = n;
    s.params = vf::lid_cavity_params(100.0);
    s.params.tol_residual_abs = 0.0;
    s.params.tol_divergence = 1e-7;
    s.max_iterations = 5000;  // multigrid cycles (about 250 on 65^3)
    s.relative_drop = 1e-7;
    runs.push_back(vf::lid_cavity_run(ctx.comm, s));
    const StepReport& rep = runs.back().run.report;
    unconverged += rep.converged ? 0 : 1;
    log += fmt::format("{}^3: {} pseudo iterations, residual drop {:.1e}, div {:.1e}, {:.1f} s{}. ", n,
                       rep.pseudo_iterations, rep.residual / rep.residual0, rep.divergence, runs.back().run.wall_seconds,
                       rep.converged ? "" : " (NOT converged)");
  }
  // Observed order of the three-grid sequence on the coarse-grid nodes of both centrelines:
  // with e_i = f_i - f_3 (i = 1, 2; the finest grid as the reference) and f_i = f + C h_i^p,
  // e_1 / e_2 = 2^p + 1, i.e. p = log2(||f_1 - f_2|| / ||f_2 - f_3||) (Richardson).
  const int nc = ns[0];
  const std::vector<double> f1 = profile_vector(runs[0].profiles, nc), f2 = profile_vector(runs[1].profiles, nc),
                            f3 = profile_vector(runs[2].profiles, nc);
  const double d12 = rms(f1, f2), d23 = rms(f2, f3);
  const double order = std::log2(d12 / d23);
  const double order_max = std::log2(max_abs(f1, f2) / max_abs(f2, f3));
  // Richardson-extrapolated profile and the estimated error of each grid against it.
  // (Only meaningful for a positive observed order; otherwise the plot shows the differences alone.)
  const bool extrapolate = std::isfinite(order) && order > 0.1;
  std::vector<double> fx(f3.size());
  const double denom = std::pow(2.0, order) - 1.0;
  for (std::size_t i = 0; i < f3.size() && extrapolate; ++i) fx[i] = f3[i] + (f3[i] - f2[i]) / denom;
  const std::string grid = fmt::format("{}^3, {}^3, {}^3 uniform", ns[0], ns[1], ns[2]);
  r.rows.push_back({"order", order, 2.0, 1.8, Sense::at_least, grid});
  r.rows.push_back({"order_max_norm", order_max, 2.0, std::nullopt, Sense::at_least, grid});
  r.rows.push_back({"unconverged_grids", double(unconverged), 0.0, 0.0, Sense::at_most, grid});
  // Plausibility against the literature: min u on the vertical centreline.
  const auto& pf = runs.back().profiles;
  const double umin = *std::min_element(pf.u.begin(), pf.u.end());
  r.rows.push_back({"min_u_vertical_centreline", umin, std::nullopt, std::nullopt, Sense::at_most,
                    fmt::format("{}^3", ns.back())});
  if (is_root(ctx.comm)) {
    {
      std::ofstream f(ctx.dir / "convergence.csv");
      f << "h,RMS |f_h - f_h/2| (centrelines)" << (extrapolate ? ",RMS |f_h - f_Richardson|" : "") << "\n";
      const std::vector<const std::vector<double>*> fs{&f1, &f2, &f3};
      for (int g = 0; g < 2; ++g) {
        f << fixed(1.0 / (ns[g] - 1)) << "," << fixed(rms(*fs[g], *fs[g + 1]));
        if (extrapolate) f << "," << fixed(rms(*fs[g], fx));
        f << "\n";
      }
      f.close();
      if (run_plot_script("plot_convergence.py", {(ctx.dir / "convergence.csv").string(),
                                                  (ctx.dir / "convergence.png").string(),
                                                  "cavity Re = 100: centreline self-convergence"}))
        r.plots.push_back("convergence.png");
    }
    // Profiles of all three grids.
    std::ofstream fu(ctx.dir / "profile_u.csv"), fv(ctx.dir / "profile_v.csv");
    fu << "y";
    fv << "x";
    for (int n : ns) fu << fmt::format(",{}^3", n), fv << fmt::format(",{}^3", n);
    fu << "\n";
    fv << "\n";
    const auto& fine = runs.back().profiles;
    for (std::size_t i = 0; i < fine.y.size(); ++i) {
      fu << fixed(fine.y[i]);
      fv << fixed(fine.x[i]);
      for (const auto& run : runs) {
        fu << "," << fixed(vf::interpolate_cubic(run.profiles.y, run.profiles.u, fine.y[i]));
        fv << "," << fixed(vf::interpolate_cubic(run.profiles.x, run.profiles.v, fine.x[i]));
      }
      fu << "\n";
      fv << "\n";
    }
    fu.close();
    fv.close();
    if (run_plot_script("plot_profiles.py",
                        {(ctx.dir / "profiles.png").string(), "cavity Re = 100, centrelines", "--panel",
                         (ctx.dir / "profile_u.csv").string(), "--ylabel", "u", "--title",
                         "u on x = z = 1/2", "--vertical", "--panel", (ctx.dir / "profile_v.csv").string(),
                         "--ylabel", "v", "--title", "v on y = z = 1/2"}))
      r.plots.push_back("profiles.png");
  }
  r.notes = fmt::format(
      "Cube [0,1]^3, lid y = 1 moving with u = 1 (the lid's edge nodes take the fixed-wall value), Re = 100, "
      "uniform nested grids, started from rest, steady pseudo iterations (FAS multigrid V-cycles) to a residual drop of 1e-7 and "
      "||div v|| < 1e-7. Data: u on the vertical and v on the horizontal centreline (through the cube centre), at "
      "the {0} nodes per line of the coarsest grid. Order p = log2(RMS(f_1 - f_2) / RMS(f_2 - f_3)), which is the "
      "Richardson estimate with the finest grid as the reference (e_i = f_i - f_3: e_1/e_2 = 2^p + 1). "
      "Differences RMS {1:.3e} and {2:.3e}; max-norm order {3:.2f}. The plot shows the successive differences and "
      "the distance of each grid from the Richardson extrapolate. {4}{5}",
      nc, d12, d23, order_max, log,
      order >= 1.8 ? ""
                   : " The order row fails, and the value is the true one: the singular lid corners or a wall "
                     "closure keep the profiles from the asymptotic range on these grids (docs/theory.md §10).");
  return r;
}

// -------------------------------------------------------------- Re = 1000 ---

struct Reference {
  std::vector<double> coord, value;  // in the hibmpm frame
  std::string error;                 // non-empty: the file could not be read
};

// Columns `coord_col` and `value_col` of an A&K CSV (comment lines start with '#'),
// mapped to the hibmpm frame: coord -> a + b coord, value -> c value.
Reference read_reference(const std::filesystem::path& path, const std::string& coord_col, const std::string& value_col,
                         double a, double b, double c) {
  Reference ref;
  try {
    const auto cols = read_csv_columns(path, {coord_col, value_col});
    for (std::size_t i = 0; i < cols[0].size(); ++i) {
      ref.coord.push_back(a + b * cols[0][i]);
      ref.value.push_back(c * cols[1][i]);
    }
  } catch (const std::runtime_error& e) {
    ref.error = e.what();
  }
  return ref;
}

double max_deviation(const std::vector<double>& x, const std::vector<double>& f, const Reference& ref,
                     double* where = nullptr) {
  double e = 0.0;
  for (std::size_t i = 0; i < ref.coord.size(); ++i) {
    const double d = std::fabs(vf::interpolate_cubic(x, f, ref.coord[i]) - ref.value[i]);
    if (d > e) {
      e = d;
      if (where) *where = ref.coord[i];
    }
  }
  return e;
}

ValidationResult run_re1000(const ValidationContext& ctx) {
  ValidationResult r;
  const bool full = ctx.mode == ValidationMode::full;
  const auto dir = shared_reference("lid_cavity_3d");
  // Table 5: v_AK(x_AK) -> u(Y = 1/2 - x_AK); Table 6: u_AK(y_AK) -> v(X = y_AK + 1/2) = -u_AK.
  const Reference ref_u = read_reference(dir / "AlbensoederKuhlmann2005_Re1000_Table5_v_along_x.csv", "x",
                                         "v_cube_rigid", 0.5, -1.0, 1.0);
  const Reference ref_v = read_reference(dir / "AlbensoederKuhlmann2005_Re1000_Table6_u_along_y.csv", "y",
                                         "u_cube_rigid", 0.5, 1.0, -1.0);
  vf::CavitySetup s;
  s.n = full ? 65 : 49;
  s.stretch = 1.5;
  s.params = vf::lid_cavity_params(1000.0);
  s.params.tol_residual_abs = 0.0;
  s.params.tol_divergence = 1e-6;
  s.max_iterations = 5000;  // multigrid cycles (635 on 65^3)
  s.relative_drop = 1e-5;
  const vf::CavityRun run = vf::lid_cavity_run(ctx.comm, s);
  const StepReport& rep = run.run.report;
  const std::string grid = fmt::format("{}^3, tanh clustering {} at all walls", s.n, s.stretch);
  double where_u = 0.0, where_v = 0.0;
  const bool have_ref = ref_u.error.empty() && ref_v.error.empty();
  const double eu = have_ref ? max_deviation(run.profiles.y, run.profiles.u, ref_u, &where_u) : std::nan("");
  const double ev = have_ref ? max_deviation(run.profiles.x, run.profiles.v, ref_v, &where_v) : std::nan("");
  r.rows.push_back({"max_err", std::max(eu, ev), 0.0, 0.02, Sense::at_most, grid});
  r.rows.push_back({"max_err_u_vertical", eu, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"max_err_v_horizontal", ev, 0.0, std::nullopt, Sense::at_most, grid});
  r.rows.push_back({"converged", rep.converged ? 1.0 : 0.0, 1.0, 1.0, Sense::at_least, grid});
  if (is_root(ctx.comm) && have_ref) {
    auto write = [&](const std::string& name, const char* coord, const char* label, const std::vector<double>& x,
                     const std::vector<double>& f) {
      std::ofstream o(ctx.dir / name);
      o << coord << "," << label << "\n";
      for (std::size_t i = 0; i < x.size(); ++i) o << fixed(x[i]) << "," << fixed(f[i]) << "\n";
    };
    const std::string lbl = fmt::format("hibmpm {}^3", s.n);
    write("profile_u.csv", "y", lbl.c_str(), run.profiles.y, run.profiles.u);
    write("profile_v.csv", "x", lbl.c_str(), run.profiles.x, run.profiles.v);
    // The reference in the hibmpm frame, written to the output folder for the plot.
    write("reference_u.csv", "y", "Albensoeder & Kuhlmann 2005 Table 5", ref_u.coord, ref_u.value);
    write("reference_v.csv", "x", "Albensoeder & Kuhlmann 2005 Table 6", ref_v.coord, ref_v.value);
    if (run_plot_script("plot_profiles.py",
                        {(ctx.dir / "profiles.png").string(), "cavity Re = 1000, centrelines", "--panel",
                         (ctx.dir / "profile_u.csv").string(), "--ref", (ctx.dir / "reference_u.csv").string(),
                         "--ylabel", "u / U_lid", "--title", "u on x = z = 1/2", "--vertical", "--panel",
                         (ctx.dir / "profile_v.csv").string(), "--ref", (ctx.dir / "reference_v.csv").string(),
                         "--ylabel", "v / U_lid", "--title", "v on y = z = 1/2"}))
      r.plots.push_back("profiles.png");
  }
  r.notes = fmt::format(
      "Cube [0,1]^3, lid y = 1 moving with u = 1, Re = 1000, {} nodes per direction clustered towards the walls "
      "(tanh, strength {}), JST dissipation eps4 = 1/32 (continuity) and 1/64 (momentum), started from rest, "
      "steady pseudo iterations: {} iterations, residual drop {:.1e}, div {:.1e}, {:.0f} s{}. Reference: "
      "Albensoeder & Kuhlmann (2005) Tables 5 and 6 (cube_rigid columns), read at run time from {} and mapped to "
      "this frame (u(y) on x = z = 1/2 is v_AK at x_AK = 1/2 - y; v(x) on y = z = 1/2 is -u_AK at y_AK = x - 1/2). "
      "hibmpm's profiles are interpolated to the reference stations with a cubic through the four nearest nodes. "
      "Largest deviation {:.4f} for u (at y = {:.4f}), {:.4f} for v (at x = {:.4f}).{}{}",
      s.n, s.stretch, rep.pseudo_iterations, rep.residual / rep.residual0, rep.divergence, run.run.wall_seconds,
      rep.converged ? "" : " (NOT converged)", dir.string(), eu, where_u, ev, where_v,
      have_ref ? "" : " Reference data missing: " + ref_u.error + " " + ref_v.error,
      std::max(eu, ev) <= 0.02
          ? ""
          : fmt::format(" The max_err row fails, and the value is the true one: {}^3 is too coarse for this bound "
                        "(measured: 0.034 on 33^3, 0.015 on 49^3, 0.0078 on 65^3, all with clustering 1.5).",
                        s.n));
  return r;
}

const bool registered_re100 = register_validation(
    {"cavity_re100",
     "Lid-driven cubic cavity at Re = 100: observed order of the centreline profiles from three nested grids.",
     run_re100});
const bool registered_re1000 = register_validation(
    {"cavity_re1000",
     "Lid-driven cubic cavity at Re = 1000: centreline profiles against Albensoeder & Kuhlmann (2005).",
     run_re1000});

}  // namespace
}  // namespace hibmpm
