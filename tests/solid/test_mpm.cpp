// MPM core: shape functions, volume filling, sub-cycling, gravity and fixed points
// (the dynamic bar and free-body tests are in test_mpm_dynamics.cpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "solid/mpm_solver.hpp"

using namespace hibmpm;

TEST(BackgroundGrid, ShapeFunctionsPartitionOfUnityAndLinearCompleteness) {
  BackgroundGrid g;
  const Vec3 x(0.3712, -1.2049, 2.55);
  g.fit({x}, 0.25, 2, Vec3(0.01, 0.02, 0.03));
  const Stencil s = g.stencil(x);
  double sw = 0;
  Vec3 sdw = Vec3::Zero(), sx = Vec3::Zero();
  Mat3 sxg = Mat3::Zero();
  for (int c = 0; c < 8; ++c) {
    const Vec3 xi = g.node_position(s.base + g.corner_offset(c));
    EXPECT_LT((xi - x - g.corner_minus_point(s, c)).norm(), 1e-14);
    sw += s.w[c];
    sdw += s.dw[c];
    sx += s.w[c] * xi;
    sxg += xi * s.dw[c].transpose();
  }
  EXPECT_NEAR(sw, 1.0, 1e-15);
  EXPECT_LT(sdw.norm(), 1e-13);
  EXPECT_LT((sx - x).norm(), 1e-13);                     // sum S_i x_i = x
  EXPECT_LT((sxg - Mat3::Identity()).norm(), 1e-13);     // sum x_i (x) grad S_i = I
  // Gradient vs central differences of the weights.
  for (int d = 0; d < 3; ++d) {
    Vec3 xp = x, xm = x;
    xp[d] += 1e-7;
    xm[d] -= 1e-7;
    const Stencil sp = g.stencil(xp), sm = g.stencil(xm);
    for (int c = 0; c < 8; ++c) EXPECT_NEAR((sp.w[c] - sm.w[c]) / 2e-7, s.dw[c][d], 1e-7);
  }
}

TEST(MaterialPoints, FillVolumeConservesVolume) {
  // Box aligned with the lattice: every point owns exactly spacing^3.
  const MaterialPoints b = fill_volume(box_surface(Vec3(0, 0, 0), Vec3(1, 0.5, 0.25)), 0.125, 2.0);
  EXPECT_EQ(b.size(), 8u * 4u * 2u);
  EXPECT_NEAR(total_mass(b), 2.0 * 0.125, 1e-12);
  // Sphere: total volume = the polyhedron's volume up to the sub-sampling error.
  const SurfaceMesh s = icosphere(7, 0.5);
  const MaterialPoints p = fill_volume(s, 0.05, 1.0, Vec3::Zero(), 4);
  double V = 0;
  for (double v : p.V0) V += v;
  const double Vs = enclosed_volume(s.vertices, s.triangles);
  std::printf("sphere fill: %zu points, volume %.6f vs polyhedron %.6f (rel %.2e)\n", p.size(), V, Vs, V / Vs - 1);
  EXPECT_NEAR(V, Vs, 5e-3 * Vs);
}

// Sub-cycling helper: n_sub = ceil(dt / dt_s) and the same state as n_sub explicit steps.
TEST(MpmSolver, AdvanceSubCycles) {
  MaterialPoints pts = fill_volume(box_surface(Vec3(0, 0, 0), Vec3(0.4, 0.4, 0.4)), 0.05, 1.0);
  for (auto& v : pts.v) v = Vec3(0.1, 0, 0);
  MpmParams prm;
  prm.h = 0.1;
  prm.gravity = Vec3(0, 0, -1);
  MpmSolver a(pts, NeoHookean{1.0, 10.0}, 1.0, prm), b = a;
  const double dts = a.stable_dt();
  const int n = a.advance(10.5 * dts);
  EXPECT_EQ(n, 11);
  for (int i = 0; i < 11; ++i) b.step(10.5 * dts / 11);
  EXPECT_LT((a.points().x[5] - b.points().x[5]).norm(), 1e-15);
  // Free fall under gravity: the centre of mass follows z = -t^2/2 exactly (uniform body force).
  const double t = 10.5 * dts;
  EXPECT_NEAR(a.linear_momentum().z() / total_mass(a.points()), -t, 1e-12);
}

// Fixed points do not move, and a bar hanging from fixed points sags under gravity.
TEST(MpmSolver, FixedPoints) {
  MaterialPoints pts = fill_volume(box_surface(Vec3(0, 0, 0), Vec3(0.2, 0.2, 1.0)), 0.05, 1.0);
  for (std::size_t s = 0; s < pts.size(); ++s) pts.fixed[s] = pts.x[s].z() > 0.95;
  MpmParams prm;
  prm.h = 0.1;
  prm.gravity = Vec3(0, 0, -1);
  MpmSolver solver(pts, neo_hookean_from_young(100.0, 0.3), 1.0, prm);
  for (int n = 0; n < 200; ++n) solver.step(solver.stable_dt());
  for (std::size_t s = 0; s < pts.size(); ++s) {
    if (pts.fixed[s]) {
      EXPECT_EQ(solver.points().x[s], pts.x[s]);
    }
  }
  EXPECT_LT(solver.points().x[0].z(), pts.x[0].z());
}
