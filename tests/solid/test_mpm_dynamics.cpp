// MPM dynamics (volumetric bodies), slow; set-ups in solid/verification.cpp, shared with the
// `bar_vibration` and `free_body` validation cases:
//  * bar_vibration: free-free axial vibration of an elastic bar, first-mode period vs 2L/c and
//    energy drift over 10 periods;
//  * free_body: a spinning, translating elastic sphere without external force, linear and angular
//    momentum over 1000 steps for FLIP, FLIP/PIC and APIC transfers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "solid/verification.hpp"

using namespace hibmpm;

// bar_vibration: first-mode period within 1% of 2L/c, energy drift over 10 periods <= 2% (pure FLIP).
TEST(MpmSolver, BarVibration) {
  double prev_err = 0;
  for (int cells : {10, 20, 40}) {
    const BarResult r = bar_vibration({.cells = cells, .flip = 1.0, .periods = 10});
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
  const BarResult r = bar_vibration({.cells = 20, .flip = 0.99, .periods = 10});
  std::printf("bar 20 cells, FLIP/PIC alpha = 0.99: period rel err %.2e, energy change over 10 periods %.2e\n",
              std::abs(r.period / r.period_exact - 1), r.energy_drift);
}

// free_body: no external force. Linear momentum is exact for every transfer (to round-off)
// when no node is cut off; angular momentum is exact only for APIC. Numbers are printed.
TEST(MpmSolver, FreeBodyMomentum) {
  const int steps = 1000;
  const FreeBodyResult flip = free_body({.transfer = Transfer::FlipPic, .flip = 1.0, .steps = steps});
  const FreeBodyResult blend = free_body({.transfer = Transfer::FlipPic, .flip = 0.99, .steps = steps});
  const FreeBodyResult apic = free_body({.transfer = Transfer::Apic, .flip = 1.0, .steps = steps});
  const FreeBodyResult cut = free_body({.transfer = Transfer::Apic, .flip = 1.0, .mass_cutoff = 1e-6, .steps = steps});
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

// rigid_vs_stiff: a stiff MPM sphere and the rigid body under gravity and a linear surface drag
// follow the same centre-of-mass trajectory; the MPM strain stays below 1e-3.
TEST(MpmSolver, RigidVsStiffBody) {
  const DragResult r = rigid_vs_stiff({.frequency = 4, .h = 0.125, .end = 0.6});
  std::printf("rigid vs stiff MPM (%ld points, %ld MPM steps, %.1f s): max trajectory difference %.2e of the "
              "path, max strain %.2e (surface points %.2e), mass difference %.2e\n",
              r.mpm_points, r.mpm_steps, r.seconds, r.max_rel_diff, r.max_strain, r.max_strain_surface,
              r.mass_rel_diff);
  EXPECT_LT(r.max_strain, 1e-3);
  EXPECT_LT(r.max_rel_diff, 0.01);
}
