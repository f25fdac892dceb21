// Inflation of a thin Mooney-Rivlin spherical membrane (paper §5.1, NUMERICS §3.4, §3.6):
// internal pressure p against the analytic thin-sphere result (standard convention,
// /work/shared/reference/balloon_mooney_rivlin/README.md)
//   p = 4 (h0/r0) (1/l - 1/l^7)(C1 + C2 l^2),
// reached by dynamic relaxation (local damping) on the MPM membrane, for icosphere meshes of
// 320, 980 and 3920 triangles (the paper's 350 / 1026 / 3782). C1 = 40, C2 = 20 are the paper's
// c1 = 20, c2 = 10 in the standard convention. The set-up is solid/verification.cpp, shared with
// the `inflating_sphere` validation case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "solid/verification.hpp"

using namespace hibmpm;

TEST(MembraneInflation, MooneyRivlinSphereVsAnalytic) {
  const std::vector<double> targets = {1.1, 1.3, 1.6};
  const InflationSetup setup;
  std::vector<double> err_prev(targets.size(), 0.0);
  for (int freq : {4, 7, 14}) {
    const InflationRun run = inflate_sphere(freq, MembraneModel::Triangles, targets, setup);
    for (std::size_t k = 0; k < run.points.size(); ++k) {
      const InflationPoint& r = run.points[k];
      const double err = std::abs(r.lambda - r.lambda_exact) / (r.lambda_exact - 1);
      std::printf("CST %4d tris: p r0/h0 = %.4f  lambda exact %.3f, mean-radius %.5f, volume %.5f; "
                  "error in (lambda-1) %.2e%s; %ld steps\n",
                  run.triangles, r.pressure * setup.r0 / setup.law.h0, r.lambda_exact, r.lambda, r.lambda_volume, err,
                  err_prev[k] > 0 ? (", ratio " + std::to_string(err_prev[k] / err)).c_str() : "", r.steps);
      EXPECT_TRUE(r.converged);
      if (err_prev[k] > 0) {
        EXPECT_LT(err, err_prev[k]);  // converges with the mesh
      }
      err_prev[k] = err;
      if (freq == 14) {
        EXPECT_LT(err, 0.01);
      }
    }
    std::printf("  (%.1f s)\n", run.seconds);
  }
  // The paper's edge model (Resolution A) on the middle mesh: same equilibrium as the triangles
  // for this equibiaxial state.
  const InflationRun edge = inflate_sphere(7, MembraneModel::Edges, targets, setup);
  for (const auto& r : edge.points) {
    std::printf("edge model %4d tris: lambda exact %.3f, mean-radius %.5f, volume %.5f (%ld steps)\n", edge.triangles,
                r.lambda_exact, r.lambda, r.lambda_volume, r.steps);
    EXPECT_LT(std::abs(r.lambda - r.lambda_exact) / (r.lambda_exact - 1), 0.05);
  }
}
