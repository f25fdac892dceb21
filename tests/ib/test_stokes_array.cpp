// Stokes flow through a simple cubic array of spheres (ib/verification.hpp, the set-up of the
// stokes_array validation case): the drag against the series of Sangani & Acrivos, converging
// at second order, and the balance force equal to the body force on all the fluid.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ib/verification.hpp"

namespace hibmpm {
namespace {

namespace vf = verification;

TEST(StokesArray, SeriesGivesZickAndHomsysTable) {
  // Zick & Homsy (1982), Table 2, simple cubic.
  EXPECT_NEAR(vf::simple_cubic_array_drag(0.027), 2.008, 1e-3);
  EXPECT_NEAR(vf::simple_cubic_array_drag(0.064), 2.810, 1e-3);
}

TEST(StokesArray, DragConvergesAtSecondOrderAndTheBalanceCarriesAllTheDrivingForce) {
  // c = 0.065 (L = 2 d), d/h 8 and 12, the case files' quadratic profile: measured +9.5 % and +4.8 %,
  // order 1.7 (2.0 with d/h 16; the curved profile -2.8 % and -1.5 %; docs/validation.md).
  std::vector<double> h, err;
  vf::StokesArraySetup s;
  for (int n : {8, 12}) {
    s.points_per_diameter = n;
    const vf::StokesArrayRun r = vf::stokes_array_run(MPI_COMM_WORLD, s);
    fmt::print("stokes array d/h {}: K {:.4f} (exact {:.4f}), balance / driving {:.6f}, {} cycles, {:.1f} s\n", n, r.k,
               r.k_exact, r.balance_over_driving, r.run.report.pseudo_iterations, r.run.wall_seconds);
    ASSERT_TRUE(r.run.report.converged);
    EXPECT_NEAR(r.balance_over_driving, 1.0, 1e-4);
    h.push_back(r.h);
    err.push_back(std::fabs(r.k / r.k_exact - 1.0));
  }
  EXPECT_LT(err[1], 0.06);
  EXPECT_GT(vf::fitted_order(h, err), 1.5);
}

}  // namespace
}  // namespace hibmpm
