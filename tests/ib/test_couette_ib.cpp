// Circular Couette flow between two immersed cylinders on a Cartesian grid (ib/verification.hpp,
// the set-up of the couette_ib validation case): second-order L2 velocity error on three small
// grids (33, 41, 49 nodes across; the coarser 25-node grid, five cells across the gap, is not yet
// in the asymptotic range: 25 -> 33 gives order 1.0), and the torque on the inner cylinder from
// the discrete momentum balance within 2.5 % (1.5 % on the finest). About 30 s.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ib/verification.hpp"

namespace hibmpm {
namespace {

TEST(IbReconstruction, CouetteSecondOrder) {
  std::vector<double> h, e;
  verification::CouetteIbSetup s;
  for (int n : {33, 41, 49}) {
    s.n = n;
    const verification::CouetteIbRun r = verification::couette_ib_run(MPI_COMM_WORLD, s);
    fmt::print(
        "couette_ib n {}: h {:.4f} L2 {:.3e} max {:.3e} iters {} conv {} torque {:.5f} (surface probes {:.5f}, "
        "exact {:.5f}) IB {} (all-fluid {}, with IB {}) {:.1f} s\n",
        n, r.h, r.run.error.l2, r.run.error.max, r.run.report.pseudo_iterations, r.run.report.converged, r.torque,
        r.torque_surface, r.torque_exact, r.stats.ib_nodes, r.stats.all_fluid, r.stats.with_ib, r.run.wall_seconds);
    EXPECT_TRUE(r.run.report.converged);
    EXPECT_EQ(r.stats.no_stencil, 0);
    // The momentum-balance torque (ImmersedBodies::momentum_wrenches) measured +2.1, +1.9 and +1.0 %
    // on these grids; the surface probes -9.7, -9.1 and -6.6 %.
    EXPECT_LT(std::fabs(r.torque / r.torque_exact - 1.0), n == 49 ? 0.015 : 0.025);
    h.push_back(r.h);
    e.push_back(r.run.error.l2);
  }
  const double order = verification::fitted_order(h, e);
  fmt::print("couette_ib fitted L2 order {:.3f}\n", order);
  EXPECT_GE(order, 1.5);
}

}  // namespace
}  // namespace hibmpm
