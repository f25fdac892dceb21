// IB reconstruction (NUMERICS §2.5-2.8): exact for linear velocity fields near a tilted plane
// and a sphere on a stretched grid (trilinear host-cell interpolation in index space reproduces
// linear fields on any cell, and the normal-line interpolation is exact for them); the pressure
// Neumann condition exact for a linear pressure whose normal gradient is -a . n; circular
// Couette flow between two immersed cylinders identical on 1 and 2 ranks (its order:
// test_couette_ib.cpp); the curved profile and the viscous pressure term against the exact Stokes
// flow past a sphere.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fluid/state.hpp"
#include "grid/petsc.hpp"
#include "grid/generators.hpp"
#include "grid/metrics.hpp"
#include "ib/classification.hpp"
#include "ib/reconstruction.hpp"
#include "ib/verification.hpp"

namespace hibmpm {
namespace {

const Eigen::Matrix3d kG = (Eigen::Matrix3d() << 0.3, -1.2, 0.7, 0.9, 0.2, -0.4, -0.5, 1.1, 0.6).finished();
const Vec3 kU0(0.2, -0.3, 0.5), kGradP(0.8, -1.5, 0.4);

Vec3 linear_velocity(const Vec3& x) { return kU0 + kG * x; }
double linear_pressure(const Vec3& x) { return 1.3 + kGradP.dot(x); }

struct Exactness {
  double err_u = 0.0, err_p = 0.0;
  ReconstructionStats stats;
};

// Fluid nodes hold the linear fields, IB nodes start from garbage; the reconstruction is
// applied until it stops changing (stencils that contain IB nodes converge iteratively).
Exactness check_linear(const SurfaceMesh& body) {
  std::array<Stretching, 3> st{};
  for (auto& a : st) a = Stretching{Stretching::Kind::both_ends, 1.2, 0.5};
  const GridRecipe recipe = cartesian_grid({21, 19, 17}, Vec3(0, 0, 0), Vec3(1, 1.1, 0.9), {false, false, false}, st);
  Grid grid(MPI_COMM_WORLD, recipe.layout, recipe.map);
  NodeFlags flags(grid);
  IbClassifier cls(grid);
  const std::vector<SurfaceMesh> bodies{body};
  const IbClassifier::Result res = cls.classify(bodies, flags);
  IbReconstruction rec(grid, flags, bodies, res.ib_nodes);
  BodyKinematics kin;
  kin.velocity = [](int, const Vec3& x) { return linear_velocity(x); };
  kin.acceleration = [](int, const Vec3&) { return Vec3(-kGradP); };  // dp/dn = -a.n = gradp.n
  rec.set_kinematics(kin);
  FlowState q(grid, "");
  for_each(grid.ghosted(), [&](int i, int j, int k) {
    const Vec3 x = grid.x(i, j, k), v = linear_velocity(x);
    const bool ib = flags(i, j, k) == NodeKind::ib;
    q.p(i, j, k) = ib ? 7.0 : linear_pressure(x);
    for (int c = 0; c < 3; ++c) q[c + 1](i, j, k) = ib ? -3.0 : v[c];
  });
  q.exchange();
  for (int it = 0; it < 60; ++it) {
    rec.apply(q);
    q.exchange();
  }
  Exactness e;
  for (const IbNode& n : res.ib_nodes) {
    const Vec3 x = grid.x(n.ijk[0], n.ijk[1], n.ijk[2]), v = linear_velocity(x);
    for (int c = 0; c < 3; ++c) e.err_u = std::max(e.err_u, std::fabs(q[c + 1](n.ijk[0], n.ijk[1], n.ijk[2]) - v[c]));
    e.err_p = std::max(e.err_p, std::fabs(q.p(n.ijk[0], n.ijk[1], n.ijk[2]) - linear_pressure(x)));
  }
  double g[2] = {e.err_u, e.err_p};
  MPI_Allreduce(MPI_IN_PLACE, g, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  e.err_u = g[0];
  e.err_p = g[1];
  e.stats = rec.stats();
  return e;
}

TEST(IbReconstruction, LinearFieldsNearTiltedPlane) {
  // A large box whose face x = 0.47 (tilted by the rotation) is the only part inside the domain.
  SurfaceMesh box = box_surface(Vec3(-3, -3, -3), Vec3(0.47 - 0.5, 3, 3), 1);
  rotate(box, rotation(Vec3(0.3, 1.0, 0.5).normalized(), 0.35));
  translate(box, Vec3(0.5, 0.55, 0.45));
  const Exactness e = check_linear(box);
  fmt::print("plane: IB {} (all-fluid host {}, with IB nodes {}, none {}), max probe/h {:.2f}, err u {:.2e} p {:.2e}\n",
             e.stats.ib_nodes, e.stats.all_fluid, e.stats.with_ib, e.stats.no_stencil, e.stats.max_probe_over_h,
             e.err_u, e.err_p);
  EXPECT_GT(e.stats.ib_nodes, 100);
  EXPECT_EQ(e.stats.no_stencil, 0);
  EXPECT_LT(e.err_u, 1e-12);
  EXPECT_LT(e.err_p, 1e-12);
}

TEST(IbReconstruction, LinearFieldsNearSphere) {
  const SurfaceMesh sphere = icosphere(7, 0.3, Vec3(0.5, 0.52, 0.47));
  const Exactness e = check_linear(sphere);
  fmt::print("sphere: IB {} (all-fluid host {}, with IB nodes {}, none {}, no projection {}), max probe/h {:.2f}, "
             "err u {:.2e} p {:.2e}\n",
             e.stats.ib_nodes, e.stats.all_fluid, e.stats.with_ib, e.stats.no_stencil, e.stats.fallback,
             e.stats.max_probe_over_h, e.err_u, e.err_p);
  EXPECT_GT(e.stats.ib_nodes, 100);
  EXPECT_GT(e.stats.fallback, 0);  // edge/vertex closest points are exercised too
  EXPECT_EQ(e.stats.no_stencil, 0);
  EXPECT_LT(e.err_u, 1e-12);
  EXPECT_LT(e.err_p, 1e-12);
}

// Surface pressure of a linear pressure field around a body with the consistent acceleration
// (dp/dn = -a.n): the probe extrapolation p_m = p_1 + (a.n) d is exact, so the force is the
// discrete sum -sum p(x_m) n_m dS_m to round-off. On a band-stretched grid whose far spacing is
// 40 times the spacing at the body: the probe distance follows the spacing near the body.
TEST(IbReconstruction, SurfacePressureForceOnBandStretchedGrid) {
  std::array<Stretching, 3> st{};
  for (auto& a : st) a = Stretching{Stretching::Kind::band, 60.0, 0.5, 0.44, 0.56};
  const GridRecipe recipe = cartesian_grid({41, 41, 41}, Vec3(-4, -4, -4), Vec3(4, 4, 4), {false, false, false}, st);
  Grid grid(MPI_COMM_WORLD, recipe.layout, recipe.map);
  NodeFlags flags(grid);
  IbClassifier cls(grid);
  const std::vector<SurfaceMesh> bodies{icosphere(6, 0.3, Vec3(0.01, -0.02, 0.015))};
  cls.classify(bodies, flags);
  BodyKinematics kin;
  kin.velocity = [](int, const Vec3&) { return Vec3::Zero(); };
  kin.acceleration = [](int, const Vec3&) { return Vec3(-kGradP); };
  FlowState q(grid, "");
  for_each(grid.ghosted(), [&](int i, int j, int k) { q.p(i, j, k) = linear_pressure(grid.x(i, j, k)); });
  const SurfaceTraction t = surface_traction(grid, flags, q, bodies[0], 0, kin, 100.0, Vec3::Zero());
  Vec3 exact = Vec3::Zero();
  for (const Tri& tr : bodies[0].triangles) {
    const Vec3 xm = (bodies[0].vertices[tr[0]] + bodies[0].vertices[tr[1]] + bodies[0].vertices[tr[2]]) / 3.0;
    exact -= linear_pressure(xm) * triangle_normal(bodies[0].vertices, tr) * triangle_area(bodies[0].vertices, tr);
  }
  const double far = recipe.map(1, 0, 0)[0] - recipe.map(0, 0, 0)[0];
  const double near = recipe.map(21, 20, 20)[0] - recipe.map(20, 20, 20)[0];
  ASSERT_GT(far, 20.0 * near);
  EXPECT_GE(t.probe_distance, 1.5 * near * (1.0 - 1e-12));
  EXPECT_LT(t.probe_distance, 1.5 * near * 1.05);  // the box grown by 3 h reaches a little beyond the band
  EXPECT_EQ(t.located, static_cast<long long>(bodies[0].triangles.size()));
  EXPECT_LT((t.force - exact).norm(), 1e-12 * exact.norm());
}

// NUMERICS §2.6 quadratic profile: exact for w_t = a s + b s^2, w_n = 0 near a wall x = x0 on a
// uniform grid (the probes along x land on nodes, so trilinear sampling is exact); the linear
// profile is not.
double plane_profile_error(ReconstructionOptions::Profile profile) {
  const double h = 1.0 / 20, x0 = 0.3 + 0.37 * h;
  const GridRecipe recipe = cartesian_grid({21, 13, 13}, Vec3(0, 0, 0), Vec3(1, 0.6, 0.6), {false, false, false});
  Grid grid(MPI_COMM_WORLD, recipe.layout, recipe.map);
  NodeFlags flags(grid);
  IbClassifier cls(grid);
  const std::vector<SurfaceMesh> bodies{box_surface(Vec3(-1, -1, -1), Vec3(x0, 2, 2), 4)};
  const IbClassifier::Result res = cls.classify(bodies, flags);
  ReconstructionOptions opt;
  opt.profile = profile;
  opt.require_all_fluid = false;  // probes at d_b + h and d_b + 2 h: on nodes
  IbReconstruction rec(grid, flags, bodies, res.ib_nodes, opt);
  BodyKinematics kin;
  kin.velocity = [](int, const Vec3&) { return Vec3(0.0, 0.4, -0.1); };
  rec.set_kinematics(kin);
  auto exact = [&](const Vec3& x) {
    const double s = x[0] - x0;
    return Vec3(0.0, 0.4 + 1.3 * s - 2.1 * s * s, -0.1 + 0.7 * s + 3.0 * s * s);
  };
  FlowState q(grid, "");
  for_each(grid.ghosted(), [&](int i, int j, int k) {
    const Vec3 v = exact(grid.x(i, j, k));
    for (int c = 0; c < 3; ++c) q[c + 1](i, j, k) = v[c];
  });
  rec.apply(q);
  double err = 0.0;
  for (const IbNode& n : res.ib_nodes) {
    const Vec3 v = exact(grid.x(n.ijk[0], n.ijk[1], n.ijk[2]));
    for (int c = 0; c < 3; ++c) err = std::max(err, std::fabs(q[c + 1](n.ijk[0], n.ijk[1], n.ijk[2]) - v[c]));
  }
  MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(rec.stats().linear_only, 0);
  return err;
}

TEST(IbReconstruction, QuadraticProfileExactForQuadraticWallLayer) {
  EXPECT_LT(plane_profile_error(ReconstructionOptions::Profile::quadratic), 1e-12);
  EXPECT_LT(plane_profile_error(ReconstructionOptions::Profile::curved), 1e-12);  // a flat wall: H = 0
  EXPECT_GT(plane_profile_error(ReconstructionOptions::Profile::linear), 1e-4);
}

// Stokes flow past a fixed sphere of radius a at the origin, unit speed along x far away; the
// pressure in units of mu U / a (times 1/Re for the solver's rho U^2).
Vec3 stokes_velocity(const Vec3& x, double a) {
  const Vec3 U(1.0, 0.0, 0.0);
  const double r = x.norm(), ux = U.dot(x);
  return U - 0.75 * a * (U / r + x * ux / std::pow(r, 3)) -
         0.25 * std::pow(a, 3) * (U / std::pow(r, 3) - 3.0 * x * ux / std::pow(r, 5));
}
double stokes_pressure(const Vec3& x, double a) {
  return -1.5 * a * x[0] / std::pow(x.norm(), 3);
}

struct StokesErrors {
  double u_rms = 0.0, p_rms = 0.0;
};

// The exact Stokes flow at every fluid node, the reconstruction iterated to its fixed point (host
// cells with IB nodes): RMS errors of velocity and pressure (in units of mu U / a) over the IB
// nodes. a / h = (n - 1) / 4; Re = U d / nu (d = 2 a = 1) sets the pressure's scale and the curved profile's
// Oseen fade (the field itself is the Stokes limit's).
StokesErrors stokes_sphere_errors(int n, ReconstructionOptions::Profile profile, bool viscous_pressure,
                                  double reynolds = 0.01) {
  const double a = 0.5, h = 2.0 / (n - 1);
  const GridRecipe recipe = cartesian_grid({n, n, n}, Vec3(-1, -1, -1), Vec3(1, 1, 1), {false, false, false});
  Grid grid(MPI_COMM_WORLD, recipe.layout, recipe.map);
  NodeFlags flags(grid);
  IbClassifier cls(grid);
  const Vec3 c = 0.23 * h * Vec3(1.0, 0.37, -0.61);            // off the nodes
  const std::vector<SurfaceMesh> bodies{icosphere(40, a, c)};  // edge 0.4 h at a/h 16
  const IbClassifier::Result res = cls.classify(bodies, flags);
  ReconstructionOptions opt;
  opt.profile = profile;
  opt.viscous_pressure = viscous_pressure;
  opt.require_all_fluid = false;
  IbReconstruction rec(grid, flags, bodies, res.ib_nodes, opt);
  BodyKinematics kin;
  kin.velocity = [](int, const Vec3&) { return Vec3::Zero(); };
  rec.set_kinematics(kin);
  rec.set_viscosity(1.0 / reynolds);
  FlowState q(grid, "");
  for_each(grid.ghosted(), [&](int i, int j, int k) {
    const Vec3 x = grid.x(i, j, k) - c;
    if (x.norm() < 0.5 * a) return;  // solid, never sampled
    const Vec3 v = stokes_velocity(x, a);
    q.p(i, j, k) = stokes_pressure(x, a) / reynolds;
    for (int m = 0; m < 3; ++m) q[m + 1](i, j, k) = v[m];
  });
  q.exchange();
  for (int it = 0; it < 60; ++it) {
    rec.apply(q);
    q.exchange();
  }
  double sum[3] = {0.0, 0.0, 0.0};
  for (const IbNode& nd : res.ib_nodes) {
    const auto [i, j, k] = nd.ijk;
    const Vec3 x = grid.x(i, j, k) - c;
    sum[0] += (Vec3(q[1](i, j, k), q[2](i, j, k), q[3](i, j, k)) - stokes_velocity(x, a)).squaredNorm();
    sum[1] += std::pow(reynolds * q.p(i, j, k) - stokes_pressure(x, a), 2);
    sum[2] += 1.0;
  }
  MPI_Allreduce(MPI_IN_PLACE, sum, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {std::sqrt(sum[0] / sum[2]), std::sqrt(sum[1] / sum[2])};
}

// The curved profile on the exact Stokes flow past a sphere (U = 1, a = 0.5, Re = U d / nu = 0.01;
// the wall pressure varies by 3 mu U / a around it). Measured: velocity RMS 3.9e-3, 1.16e-3, 3.3e-4 at a/h 4, 8, 16
// (order 1.77) against the quadratic profile's 2.1e-2, 5.3e-3, 1.0e-3; pressure RMS at a/h 8 2.2e-2 with the viscous
// term, 0.39 without (the Neumann copy of p is first order where dp/dn != 0).
TEST(IbReconstruction, CurvedProfileAndViscousPressureOnStokesFlowPastASphere) {
  using P = ReconstructionOptions::Profile;
  const StokesErrors c4 = stokes_sphere_errors(17, P::curved, true), c8 = stokes_sphere_errors(33, P::curved, true),
                     c16 = stokes_sphere_errors(65, P::curved, true);
  const StokesErrors q8 = stokes_sphere_errors(33, P::quadratic, true), n8 = stokes_sphere_errors(33, P::curved, false);
  const double order = std::log2(c4.u_rms / c16.u_rms) / 2.0;
  fmt::print(
      "Stokes sphere: curved u RMS {:.3e} {:.3e} {:.3e} (order {:.2f}), quadratic {:.3e}; p RMS {:.3e}, without "
      "the viscous term {:.3e}\n",
      c4.u_rms, c8.u_rms, c16.u_rms, order, q8.u_rms, c8.p_rms, n8.p_rms);
  EXPECT_LT(c8.u_rms, 0.3 * q8.u_rms);
  EXPECT_GE(order, 1.6);
  EXPECT_LT(c8.p_rms, 0.1 * n8.p_rms);
  EXPECT_LT(c8.p_rms, 0.01 * 3.0);
}

// Beyond the Oseen distance the curved profile fades into the quadratic one: with Re = U d / nu =
// 1000 the probe Reynolds number is about 30 at a/h 8, so H' is about H / 30 and the two
// reconstruct the same field to within a few per cent of the curved profile's gain at Re 0.01
// (measured 3 %).
TEST(IbReconstruction, CurvedProfileFadesIntoTheQuadraticBeyondTheOseenDistance) {
  using P = ReconstructionOptions::Profile;
  const double quadratic = stokes_sphere_errors(33, P::quadratic, false, 1000.0).u_rms;
  const double faded = stokes_sphere_errors(33, P::curved, false, 1000.0).u_rms;
  const double stokes = stokes_sphere_errors(33, P::curved, false, 0.01).u_rms;
  fmt::print("a/h 8: quadratic u RMS {:.4e}, curved at Re 1000 {:.4e}, at Re 0.01 {:.4e}\n", quadratic, faded, stokes);
  EXPECT_LT(std::fabs(faded - quadratic), 0.05 * (quadratic - stokes));
}

verification::CouetteIbRun couette(MPI_Comm comm, int n, int mg) {
  verification::CouetteIbSetup s;
  s.n = n;
  s.multigrid_levels = mg;
  return verification::couette_ib_run(comm, s);
}

// The parallel run on all ranks equals the serial run of the same grid on every rank.
TEST(IbReconstruction, CouetteParallelEqualsSerial) {
  const verification::CouetteIbRun par = couette(MPI_COMM_WORLD, 25, 1);
  const verification::CouetteIbRun ser = couette(PETSC_COMM_SELF, 25, 1);
  fmt::print("couette_ib 25: parallel L2 {:.15e} torque {:.15e} iters {}; serial L2 {:.15e} torque {:.15e} iters {}\n",
             par.run.error.l2, par.torque, par.run.report.pseudo_iterations, ser.run.error.l2, ser.torque,
             ser.run.report.pseudo_iterations);
  EXPECT_EQ(par.stats.ib_nodes, ser.stats.ib_nodes);
  EXPECT_EQ(par.stats.all_fluid, ser.stats.all_fluid);
  EXPECT_EQ(par.fluid_nodes, ser.fluid_nodes);
  EXPECT_NEAR(par.run.error.l2, ser.run.error.l2, 1e-10 * ser.run.error.l2);
  EXPECT_NEAR(par.run.error.max, ser.run.error.max, 1e-10 * ser.run.error.max);
  EXPECT_NEAR(par.torque, ser.torque, 1e-10 * std::fabs(ser.torque));
  EXPECT_NEAR(par.run.report.pseudo_iterations, ser.run.report.pseudo_iterations, 1);
}

}  // namespace
}  // namespace hibmpm
