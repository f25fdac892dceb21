// MPM dynamics (volumetric bodies), slow:
//  * bar_vibration: free-free axial vibration of an elastic bar, first-mode period vs 2L/c and
//    energy drift over 10 periods;
//  * free_body: a spinning, translating elastic sphere without external force, linear and angular
//    momentum over 1000 steps for FLIP, FLIP/PIC and APIC transfers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "solid/mpm_solver.hpp"

using namespace hibmpm;

namespace {
// Free-free bar [0, L] x [0, b]^2 along x, nu = 0 (so that the 1-D bar speed sqrt(E/rho) is also
// the P-wave speed and the lateral surfaces play no role). Mode 1: u = A cos(pi x / L) sin(w t),
// w = pi c / L, period 2L/c.
struct BarResult {
  double period, period_exact, energy_drift;
  long steps, points;
  double seconds;
};
BarResult run_bar(int cells, double flip, int periods) {
  const double L = 1.0, E = 1.0, rho = 1.0, h = L / cells, b = 2 * h;
  const NeoHookean mat{E / 4.0, E / 3.0};  // mu = E/2, k = E/3: nu = 0
  MaterialPoints pts = fill_volume(box_surface(Vec3(0, 0, 0), Vec3(L, b, b)), h / 2, rho);
  const double c = std::sqrt(E / rho), v0 = 1e-4 * c;
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = Vec3(v0 * std::cos(std::numbers::pi * pts.x[s].x() / L), 0, 0);
  MpmParams prm;
  prm.h = h;
  prm.flip = flip;
  prm.cfl = 0.2;
  MpmSolver solver(pts, mat, rho, prm);
  const double dt = solver.stable_dt();
  const double T_exact = 2 * L / c;
  // End separation minus its initial value: proportional to sin(w t) for mode 1 (even modes cancel).
  auto ends = [&]() {
    double l = 0, r = 0;
    int nl = 0, nr = 0;
    for (std::size_t s = 0; s < solver.points().size(); ++s) {
      const double X = pts.x[s].x();
      if (X < h / 2) l += solver.points().x[s].x(), ++nl;
      if (X > L - h / 2) r += solver.points().x[s].x(), ++nr;
    }
    return r / nr - l / nl;
  };
  const double d0 = ends();
  const double e0 = solver.kinetic_energy() + solver.strain_energy();
  double drift = 0, prev = 0, t = 0;
  std::vector<double> crossings;
  const long nsteps = long(std::ceil(periods * T_exact / dt));
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 0; n < nsteps; ++n) {
    solver.step(dt);
    t += dt;
    const double d = ends() - d0;
    if (n > 0 && ((prev < 0) != (d < 0))) crossings.push_back(t - dt * d / (d - prev));
    prev = d;
    const double e = solver.kinetic_energy() + solver.strain_energy();
    drift = std::max(drift, std::abs(e - e0) / e0);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double T = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  return {T, T_exact, drift, nsteps, long(pts.size()), secs};
}
}  // namespace

// bar_vibration: first-mode period within 1% of 2L/c, energy drift over 10 periods <= 2% (pure FLIP).
TEST(MpmSolver, BarVibration) {
  double prev_err = 0;
  for (int cells : {10, 20, 40}) {
    const BarResult r = run_bar(cells, 1.0, 10);
    const double err = std::abs(r.period / r.period_exact - 1);
    std::printf("bar %2d cells (%ld points, %ld steps, %.2f s): period %.6f vs 2L/c = %.6f, rel err %.2e%s, "
                "energy drift (10 periods, FLIP) %.2e\n",
                cells, r.points, r.steps, r.seconds, r.period, r.period_exact, err,
                prev_err > 0 ? (", order " + std::to_string(std::log2(prev_err / err))).c_str() : "", r.energy_drift);
    prev_err = err;
    if (cells == 40) {
      EXPECT_LT(err, 0.01);
      EXPECT_LT(r.energy_drift, 0.02);
    }
  }
  const BarResult r = run_bar(20, 0.99, 10);
  std::printf("bar 20 cells, FLIP/PIC alpha = 0.99: period rel err %.2e, energy change over 10 periods %.2e\n",
              std::abs(r.period / r.period_exact - 1), r.energy_drift);
}

namespace {
struct FreeBodyResult {
  double dP, dL, dE;
};
FreeBodyResult run_free_body(Transfer tr, double flip, double cutoff, int steps) {
  const double R = 0.5, h = 0.1;
  MaterialPoints pts = fill_volume(icosphere(7, R), h / 2, 1.0, Vec3(0.013, 0.007, 0.003));
  const Vec3 V(0.3, 0.1, -0.05), omega(0.2, -0.3, 1.0);
  for (std::size_t s = 0; s < pts.size(); ++s) pts.v[s] = V + omega.cross(pts.x[s]);
  MpmParams prm;
  prm.h = h;
  prm.transfer = tr;
  prm.flip = flip;
  prm.mass_cutoff = cutoff;
  MpmSolver solver(pts, neo_hookean_from_young(10.0, 0.3), 1.0, prm);
  const Vec3 P0 = solver.linear_momentum(), L0 = solver.angular_momentum();
  const double E0 = solver.kinetic_energy();
  const double dt = solver.stable_dt();
  for (int n = 0; n < steps; ++n) solver.step(dt);
  return {(solver.linear_momentum() - P0).norm() / P0.norm(), (solver.angular_momentum() - L0).norm() / L0.norm(),
          (solver.kinetic_energy() + solver.strain_energy()) / E0 - 1};
}
}  // namespace

// free_body: no external force. Linear momentum is exact for every transfer (to round-off)
// when no node is cut off; angular momentum is exact only for APIC. Numbers are printed.
TEST(MpmSolver, FreeBodyMomentum) {
  const int steps = 1000;
  const FreeBodyResult flip = run_free_body(Transfer::FlipPic, 1.0, 0.0, steps);
  const FreeBodyResult blend = run_free_body(Transfer::FlipPic, 0.99, 0.0, steps);
  const FreeBodyResult apic = run_free_body(Transfer::Apic, 1.0, 0.0, steps);
  const FreeBodyResult cut = run_free_body(Transfer::Apic, 1.0, 1e-6, steps);
  std::printf("free body, %d steps, relative change of P, L, total energy:\n", steps);
  std::printf("  FLIP            %.2e %.2e %+.2e\n", flip.dP, flip.dL, flip.dE);
  std::printf("  FLIP/PIC 0.99   %.2e %.2e %+.2e\n", blend.dP, blend.dL, blend.dE);
  std::printf("  APIC            %.2e %.2e %+.2e\n", apic.dP, apic.dL, apic.dE);
  std::printf("  APIC cutoff1e-6 %.2e %.2e %+.2e\n", cut.dP, cut.dL, cut.dE);
  EXPECT_LT(flip.dP, 1e-10);
  EXPECT_LT(blend.dP, 1e-10);
  EXPECT_LT(apic.dP, 1e-10);
  EXPECT_LT(apic.dL, 1e-10);
}

