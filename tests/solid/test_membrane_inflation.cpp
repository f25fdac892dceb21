// Inflation of a thin Mooney-Rivlin spherical membrane (paper §5.1, NUMERICS §3.4, §3.6):
// internal pressure p against the analytic thin-sphere result (standard convention,
// /work/shared/reference/balloon_mooney_rivlin/README.md)
//   p = 4 (h0/r0) (1/l - 1/l^7)(C1 + C2 l^2),
// reached by dynamic relaxation (local damping) on the MPM membrane, for icosphere meshes of
// 320, 980 and 3920 triangles (the paper's 350 / 1026 / 3782). C1 = 40, C2 = 20 are the paper's
// c1 = 20, c2 = 10 in the standard convention.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "solid/mpm_solver.hpp"

using namespace hibmpm;

namespace {
constexpr double kC1 = 40.0, kC2 = 20.0, kH0 = 0.01, kR0 = 1.0;

double p_analytic(double l) { return 4 * (kH0 / kR0) * (1 / l - std::pow(l, -7)) * (kC1 + kC2 * l * l); }

double mean_radius(const MaterialPoints& p) {
  double r = 0;
  for (const Vec3& x : p.x) r += x.norm();
  return r / double(p.size());
}

// Runs until the fastest point moves slower than tol (relative to the membrane wave speed).
long relax(MpmSolver& s, double p, double vtol, long max_steps) {
  s.set_pressure(p);
  long n = 0;
  for (; n < max_steps; ++n) {
    s.step(s.stable_dt());
    if (n % 50 == 49) {
      double vmax = 0;
      for (const Vec3& v : s.points().v) vmax = std::max(vmax, v.norm());
      if (vmax < vtol) break;
    }
  }
  return n + 1;
}

struct InflationRow {
  int tris;
  double lambda_target, lambda_mean, lambda_vol;
  long steps;
};

std::vector<InflationRow> inflate(int freq, MembraneModel model, const std::vector<double>& targets) {
  const SurfaceMesh mesh = icosphere(freq, kR0);
  double edge = 0;
  for (const Tri& t : mesh.triangles) edge += (mesh.vertices[t[1]] - mesh.vertices[t[0]]).norm();
  edge /= double(mesh.triangles.size());
  MpmParams prm;
  prm.h = 1.5 * edge;  // NUMERICS §3.4: background cell 1-2 x point spacing
  prm.flip = 0.0;  // PIC: damps the point modes the grid does not see (FLIP leaves them ringing)
  prm.cfl = 0.2;
  prm.local_damping = 0.3;
  const MembraneMooneyRivlin law{kC1, kC2, kH0};
  MpmSolver solver(mesh, law, 1.0, model, prm);
  const double r0 = mean_radius(solver.points());
  const double V0 = enclosed_volume(mesh.vertices, mesh.triangles);
  const double cm = std::sqrt(law.area_modulus() / 1.0);
  std::vector<InflationRow> rows;
  for (double lt : targets) {  // pressure raised in increments, each relaxed from the previous state
    const long steps = relax(solver, p_analytic(lt), 1e-5 * cm, 20000);
    const double lv = std::cbrt(enclosed_volume(solver.points().x, mesh.triangles) / V0);
    rows.push_back({int(mesh.triangles.size()), lt, mean_radius(solver.points()) / r0, lv, steps});
  }
  return rows;
}
}  // namespace

TEST(MembraneInflation, MooneyRivlinSphereVsAnalytic) {
  const std::vector<double> targets = {1.1, 1.3, 1.6};
  std::vector<double> err_prev(targets.size(), 0.0);
  for (int freq : {4, 7, 14}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto rows = inflate(freq, MembraneModel::Triangles, targets);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const InflationRow& r = rows[k];
      const double err = std::abs(r.lambda_mean - r.lambda_target) / (r.lambda_target - 1);
      std::printf("CST %4d tris: p r0/h0 = %.4f  lambda target %.3f, mean-radius %.5f, volume %.5f; "
                  "error in (lambda-1) %.2e%s; %ld steps\n",
                  r.tris, p_analytic(r.lambda_target) * kR0 / kH0, r.lambda_target, r.lambda_mean, r.lambda_vol,
                  err, err_prev[k] > 0 ? (", ratio " + std::to_string(err_prev[k] / err)).c_str() : "", r.steps);
      err_prev[k] = err;
      if (freq == 14) {
        EXPECT_LT(err, 0.01);
      }
    }
    std::printf("  (%.1f s)\n", secs);
  }
  // The paper's edge model (Resolution A) on the middle mesh.
  for (const auto& r : inflate(7, MembraneModel::Edges, targets))
    std::printf("edge model %4d tris: lambda target %.3f, mean-radius %.5f, volume %.5f (%ld steps)\n", r.tris,
                r.lambda_target, r.lambda_mean, r.lambda_vol, r.steps);
}
