// Rigid-body option (solid/rigid_body.hpp): mass properties from the surface, free fall, linear
// drag (analytic exponential), torque-free precession of a symmetric top, conservation for an
// asymmetric body, fixed and prescribed motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "solid/rigid_body.hpp"
#include "solid/verification.hpp"

using namespace hibmpm;

TEST(RigidBody, MassPropertiesOfBoxAndSphere) {
  const double a = 1.0, b = 0.6, c = 0.4, rho = 2.0;
  const SurfaceMesh box = box_surface(Vec3(0.1, -0.2, 0.3), Vec3(0.1 + a, -0.2 + b, 0.3 + c), 2);
  const MassProperties p = solid_mass_properties(box, rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(p.mass, m, 1e-12);
  EXPECT_LT((p.centre - Vec3(0.1 + a / 2, -0.2 + b / 2, 0.3 + c / 2)).norm(), 1e-12);
  const Mat3 I = Vec3(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12).asDiagonal();
  EXPECT_LT((p.inertia - I).norm(), 1e-12);
  // Thin shell of the unit cube: each face of mass m/6; I = 5/18 m a^2 about every axis.
  const MassProperties s = shell_mass_properties(box_surface(Vec3::Zero(), Vec3::Ones(), 1), 1.0);
  EXPECT_NEAR(s.mass, 6.0, 1e-12);
  EXPECT_LT((s.inertia - 5.0 / 18.0 * 6.0 * Mat3::Identity()).norm(), 1e-12);
  // Icosphere: isotropic (icosahedral symmetry) and close to 2/5 m R^2 (solid), 2/3 m R^2 (shell).
  const double R = 0.5;
  const SurfaceMesh sph = icosphere(14, R, Vec3(1, 2, 3));
  const MassProperties ps = solid_mass_properties(sph, 1.0), pm = shell_mass_properties(sph, 1.0);
  EXPECT_LT((ps.centre - Vec3(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((ps.inertia - ps.inertia(0, 0) * Mat3::Identity()).norm(), 1e-11 * ps.inertia(0, 0));
  EXPECT_NEAR(ps.inertia(0, 0) / (ps.mass * R * R), 0.4, 4e-3);
  EXPECT_NEAR(pm.inertia(0, 0) / (pm.mass * R * R), 2.0 / 3.0, 4e-3);
}

TEST(RigidBody, FreeFallIsExact) {
  const SurfaceMesh s = icosphere(4, 0.5);
  RigidBody body(s, solid_mass_properties(s, 3.0));
  const Vec3 g(0, 0, -9.81), v0(1, -0.5, 2);
  body.set_gravity(g);
  body.set_velocity(v0, Vec3::Zero());
  const std::vector<Vec3> none(s.vertices.size(), Vec3::Zero());
  const double dt = 0.013;
  for (int n = 0; n < 100; ++n) body.step(dt, none);
  const double t = 100 * dt;
  EXPECT_LT((body.centre() - (v0 * t + 0.5 * g * t * t)).norm(), 1e-11);
  EXPECT_LT((body.velocity() - (v0 + g * t)).norm(), 1e-12);
}

namespace {
// Sphere under gravity and the drag traction -c v, coupled explicitly with step dt. Returns the
// largest errors of the centre (relative to its path) and of omega (relative to omega0) against
// v' = g - k v, k = c A / m, and omega' = -k_r omega, k_r = c (2/3) A R^2 / I.
std::pair<double, double> drag_errors(double dt) {
  const double R = 0.5, c = 0.5, T = 2.0;
  const SurfaceMesh s = icosphere(7, R);
  const MassProperties mp = solid_mass_properties(s, 1.0);
  RigidBody body(s, mp);
  const Vec3 g(0, 0, -1), v0(1, 0, 0.5), w0(0.3, 0, 2);
  body.set_gravity(g);
  body.set_velocity(v0, w0);
  const double A = surface_area(s.vertices, s.triangles);
  const double k = c * A / mp.mass, kr = c * 2.0 / 3.0 * A * R * R / mp.inertia(0, 0);
  double ex = 0, ew = 0, span = 0;
  const long n = std::lround(T / dt);
  for (long i = 1; i <= n; ++i) {
    body.step(dt, linear_drag_forces(body.node_positions(), body.node_velocities(), s.triangles, c));
    const double t = double(i) * dt, e = std::exp(-k * t);
    const Vec3 vT = g / k;
    const Vec3 x = vT * t + (v0 - vT) * (1 - e) / k;
    span = std::max(span, x.norm());
    ex = std::max(ex, (body.centre() - x).norm());
    ew = std::max(ew, (body.angular_velocity() - w0 * std::exp(-kr * t)).norm() / w0.norm());
  }
  return {ex / span, ew};
}
}  // namespace

// Linear drag: analytic exponentials, first order in the coupling step (forces from the state at
// the start of the step, as the explicit fluid coupling does).
TEST(RigidBody, LinearDragAnalytic) {
  const auto [x1, w1] = drag_errors(2e-3);
  const auto [x2, w2] = drag_errors(1e-3);
  std::printf("linear drag: dt 2e-3 -> %.2e (x), %.2e (omega); dt 1e-3 -> %.2e, %.2e\n", x1, w1, x2, w2);
  EXPECT_LT(x2, 2e-3);
  EXPECT_LT(w2, 5e-3);
  EXPECT_NEAR(x1 / x2, 2.0, 0.2);  // first order
  EXPECT_NEAR(w1 / w2, 2.0, 0.2);
}

// Torque-free symmetric top (I1 = I2 != I3): L is constant and the symmetry axis precesses
// about it at Omega = |L| / I1. Second order in dt.
TEST(RigidBody, TorqueFreeSymmetricTopPrecession) {
  const SurfaceMesh s = box_surface(Vec3(-0.2, -0.2, -0.5), Vec3(0.2, 0.2, 0.5), 1);
  const MassProperties mp = solid_mass_properties(s, 1.0);
  auto axis_error = [&](double dt) {
    RigidBody body(s, mp);
    body.set_velocity(Vec3::Zero(), Vec3(1.0, 0.0, 3.0));
    const Vec3 L = body.angular_momentum();
    const double Omega = L.norm() / mp.inertia(0, 0), T = 3.0;
    const std::vector<Vec3> none(s.vertices.size(), Vec3::Zero());
    const long n = std::lround(T / dt);
    for (long i = 0; i < n; ++i) body.step(dt, none);
    const Vec3 e3 = Eigen::AngleAxisd(Omega * T, L.normalized()) * Vec3::UnitZ();
    EXPECT_LT((body.angular_momentum() - L).norm(), 1e-14 * L.norm());
    return (body.rotation().col(2) - e3).norm();
  };
  const double e1 = axis_error(1e-2), e2 = axis_error(5e-3);
  std::printf("symmetric top: axis error %.2e (dt 1e-2), %.2e (dt 5e-3), ratio %.2f\n", e1, e2, e1 / e2);
  EXPECT_LT(e2, 1e-3);
  EXPECT_NEAR(e1 / e2, 4.0, 0.5);
}

// Asymmetric body (three different moments) spinning near its unstable middle axis: the angular
// momentum is conserved exactly and the kinetic energy to O(dt^2) without drift.
TEST(RigidBody, AsymmetricBodyConservation) {
  const SurfaceMesh s = box_surface(Vec3(-0.5, -0.3, -0.1), Vec3(0.5, 0.3, 0.1), 1);
  RigidBody body(s, solid_mass_properties(s, 1.0));
  body.set_velocity(Vec3(0.1, 0, 0), Vec3(0.02, 5.0, 0.03));  // near the intermediate axis: tumbles
  const Vec3 L0 = body.angular_momentum();
  const double E0 = body.kinetic_energy();
  const std::vector<Vec3> none(s.vertices.size(), Vec3::Zero());
  double dE = 0, min_alignment = 1;
  for (int n = 0; n < 4000; ++n) {
    body.step(1e-3, none);
    dE = std::max(dE, std::abs(body.kinetic_energy() / E0 - 1));
    min_alignment = std::min(min_alignment, std::abs(body.rotation().col(1).dot(Vec3::UnitY())));
    // omega and L stay consistent with the current inertia tensor
    ASSERT_LT((body.inertia() * body.angular_velocity() - body.angular_momentum()).norm(), 1e-12 * L0.norm());
  }
  std::printf("asymmetric body: |L - L0|/|L0| = %.2e, max |E/E0 - 1| = %.2e\n",
              (body.angular_momentum() - L0).norm() / L0.norm(), dE);
  EXPECT_LT((body.angular_momentum() - L0).norm(), 1e-14 * L0.norm());
  EXPECT_LT(dE, 1e-4);
  // It did tumble: the body's middle axis turned over (Dzhanibekov flip).
  EXPECT_LT(min_alignment, 0.5);
}

TEST(RigidBody, FixedAndPrescribedMotion) {
  const SurfaceMesh s = icosphere(4, 0.5);
  const std::vector<Vec3> push(s.vertices.size(), Vec3(1, 2, 3));
  RigidBody fixed(s, solid_mass_properties(s, 1.0), RigidBodyMotion::fixed);
  fixed.set_gravity(Vec3(0, 0, -10));
  for (int n = 0; n < 10; ++n) fixed.step(0.1, push);
  EXPECT_EQ(fixed.centre(), solid_mass_properties(s, 1.0).centre);
  EXPECT_EQ(fixed.node_positions()[7], s.vertices[7]);

  // Oscillating translation v = (sin t, 0, 0) and a constant spin about z.
  RigidBody moving(s, solid_mass_properties(s, 1.0), RigidBodyMotion::prescribed);
  moving.set_prescription([](double t, Vec3& v, Vec3& w) {
    v = Vec3(std::sin(t), 0, 0);
    w = Vec3(0, 0, 2.0);
  });
  const double dt = 1e-3;
  for (int n = 0; n < 1000; ++n) moving.step(dt, push);
  EXPECT_NEAR(moving.centre().x(), 1 - std::cos(1.0), 1e-6);  // trapezoidal rule, O(dt^2)
  EXPECT_LT((moving.angular_velocity() - Vec3(0, 0, 2)).norm(), 1e-12);
  const Vec3 r = moving.node_positions()[0] - moving.centre();
  EXPECT_LT((r - Eigen::AngleAxisd(2.0 - 0.5 * dt * 2.0, Vec3::UnitZ()) * s.vertices[0]).norm(), 1e-12)
      << "rotated by the mean angular velocity of each step";
}
