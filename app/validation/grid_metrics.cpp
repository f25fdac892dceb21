// Validation of the grid metrics: the discrete geometric conservation law on
// a randomly perturbed grid, and second-order convergence of the metrics of a
// smooth non-orthogonal analytic mapping.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "grid/metrics.hpp"
#include "validation.hpp"

namespace hibmpm {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kAmp = 0.05;

// Periodic smooth mapping of the unit cube, x(s) with s = index / N.
Vec3 mapping(const Vec3& s) {
  return {s[0] + kAmp * std::sin(kTwoPi * s[1]) * std::sin(kTwoPi * s[2]),
          s[1] + kAmp * std::sin(kTwoPi * s[2]) * std::sin(kTwoPi * s[0]),
          s[2] + kAmp * std::sin(kTwoPi * s[0]) * std::sin(kTwoPi * s[1])};
}

// d x / d s_l of the mapping.
Vec3 tangent(const Vec3& s, int l) {
  auto c = [&](int d) { return kAmp * kTwoPi * std::cos(kTwoPi * s[d]); };
  auto sn = [&](int d) { return std::sin(kTwoPi * s[d]); };
  Vec3 t = Vec3::Unit(l);
  if (l == 0) t += Vec3(0, sn(2) * c(0), sn(1) * c(0));
  if (l == 1) t += Vec3(c(1) * sn(2), 0, sn(0) * c(1));
  if (l == 2) t += Vec3(sn(1) * c(2), sn(0) * c(2), 0);
  return t;
}

// Largest relative error of the volume and node area vectors against the
// analytic values (index-unit derivatives are tangent / N).
double metric_error(MPI_Comm comm, int n) {
  GridLayout layout;
  layout.n = {n, n, n};
  layout.periodic = {true, true, true};
  for (int d = 0; d < 3; ++d) layout.period_shift[d] = Vec3::Unit(d);
  Grid grid(comm, layout, [n](int i, int j, int k) { return mapping(Vec3(i, j, k) / n); });
  Metrics m(grid);
  double err = 0.0;
  for_each(grid.owned(), [&](int i, int j, int k) {
    const Vec3 s = Vec3(i, j, k) / n;
    const Vec3 t[3] = {tangent(s, 0) / n, tangent(s, 1) / n, tangent(s, 2) / n};
    const double vol = t[0].dot(t[1].cross(t[2]));
    err = std::max(err, std::abs(m.volume(i, j, k) - vol) / vol);
    for (int l = 0; l < 3; ++l) {
      const Vec3 exact = t[(l + 1) % 3].cross(t[(l + 2) % 3]);
      Vec3 a;
      for (int c = 0; c < 3; ++c) a[c] = m.node_area[l][c](i, j, k);
      err = std::max(err, (a - exact).norm() / exact.norm());
    }
  });
  double all = 0;
  MPI_Allreduce(&err, &all, 1, MPI_DOUBLE, MPI_MAX, comm);
  return all;
}

double perturbed_gcl_defect(MPI_Comm comm, int n) {
  auto recipe_map = [n](int i, int j, int k) {
    // Deterministic per-node perturbation of +-20% of the spacing.
    std::mt19937_64 rng(std::uint64_t(i) * 73856093ULL ^ std::uint64_t(j) * 19349663ULL ^ std::uint64_t(k) * 83492791ULL);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    const double h = 1.0 / (n - 1);
    Vec3 x(i * h, j * h, k * h);
    const bool interior = i > 0 && j > 0 && k > 0 && i < n - 1 && j < n - 1 && k < n - 1;
    if (interior) x += h * Vec3(u(rng), u(rng), u(rng));
    return x;
  };
  GridLayout layout;
  layout.n = {n, n, n};
  Grid grid(comm, layout, recipe_map);
  return Metrics(grid).gcl_defect();
}

ValidationResult run(const ValidationContext& ctx) {
  ValidationResult r;
  const std::vector<int> ns = ctx.mode == ValidationMode::full ? std::vector<int>{24, 48, 96}
                                                               : std::vector<int>{12, 24, 48};
  std::vector<double> errors;
  for (int n : ns) errors.push_back(metric_error(ctx.comm, n));
  const double order = std::log(errors[1] / errors[2]) / std::log(2.0);
  r.rows.push_back({"order", order, 2.0, 1.9, ValidationRow::Sense::at_least,
                    fmt::format("{}^3, {}^3, {}^3 periodic sinusoidal mapping", ns[0], ns[1], ns[2])});
  const int ng = ctx.mode == ValidationMode::full ? 64 : 32;
  r.rows.push_back({"gcl_defect", perturbed_gcl_defect(ctx.comm, ng), 0.0, 1e-13, ValidationRow::Sense::at_most,
                    fmt::format("{}^3, nodes perturbed by 20% of h", ng)});
  if (mpi_rank(ctx.comm) == 0) {
    std::ofstream csv(ctx.dir / "convergence.csv");
    csv << "h,metric error\n";
    for (std::size_t i = 0; i < ns.size(); ++i) csv << fmt::format("{},{}\n", 1.0 / ns[i], errors[i]);
    csv.close();
    if (run_plot_script("plot_convergence.py", {(ctx.dir / "convergence.csv").string(),
                                                (ctx.dir / "convergence.png").string(), "grid metrics"}))
      r.plots.push_back("convergence.png");
  }
  r.notes = "Largest relative error of the dual-cell volume and node area vectors against the analytic metrics of "
            "x = s + 0.05 sin(2 pi s_j) sin(2 pi s_k) (cyclic), and the largest relative sum of the six face "
            "vectors of a dual cell on a randomly perturbed grid (zero to round-off by construction).";
  return r;
}

const bool registered = register_validation(
    {"grid_metrics", "Metric terms of the curvilinear grid: geometric conservation and second-order accuracy.", run});

}  // namespace
}  // namespace hibmpm
