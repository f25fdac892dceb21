// Membrane laws and discrete membrane forces (NUMERICS §3.4): S vs finite-difference 2 dW/dC,
// triangle nodal forces vs -dE/dx, equibiaxial and biaxial tensions vs the analytic formulas,
// the edge model (Resolution A) vs -T grad(A) on a uniformly stretched sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solid/membrane.hpp"

using namespace hibmpm;

using Mat3 = Eigen::Matrix3d;

namespace {
// 2 dW/dC with the entries of C perturbed independently (central differences, step 1e-6).
template <class Law>
Mat2 fd_pk2(const Law& law, const Mat2& C) {
  const double h = 1e-6;
  Mat2 S;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      Mat2 Cp = C, Cm = C;
      Cp(a, b) += h;
      Cm(a, b) -= h;
      S(a, b) = 2 * (law.energy(Cp) - law.energy(Cm)) / (2 * h);
    }
  return S;
}
// Cauchy membrane tension tensor (3x3, force per current length) of one triangle.
template <class Law>
Mat3 cauchy_tension(const Law& law, const Mat32& F) {
  const Mat2 C = F.transpose() * F;
  const double Js = std::sqrt(C.determinant());
  return F * law.pk2(C) * F.transpose() / Js;
}
}  // namespace

TEST(MembraneLaw, Pk2MatchesEnergyDerivative) {
  const MembraneMooneyRivlin mr{0.7, 0.3, 0.1};
  const MembraneNeoHookean nh{0.45};
  Mat32 F;
  F << 1.2, 0.1, -0.05, 0.9, 0.2, 0.1;
  const Mat2 C = F.transpose() * F;
  const double e1 = (mr.pk2(C) - fd_pk2(mr, C)).norm() / mr.pk2(C).norm();
  const double e2 = (nh.pk2(C) - fd_pk2(nh, C)).norm() / nh.pk2(C).norm();
  std::printf("relative FD mismatch of S: MR %.2e, NH %.2e\n", e1, e2);
  EXPECT_LT(e1, 1e-6);
  EXPECT_LT(e2, 1e-6);
  // Stress free at rest.
  EXPECT_LT(mr.pk2(Mat2::Identity()).norm(), 1e-15);
  EXPECT_LT(nh.pk2(Mat2::Identity()).norm(), 1e-15);
}

// Equibiaxial F = l I (in plane): Js = l^2, Cauchy tension = S11.
//   MR:  T = 2 h0 (1 - l^-6)(c1 + c2 l^2);   NH: T = (Eh/(3 l^2)) (l^2 - l^-4).
TEST(MembraneLaw, EquibiaxialTensionMatchesAnalytic) {
  const MembraneMooneyRivlin mr{40.0, 20.0, 0.01};
  const MembraneNeoHookean nh{0.45};
  for (double l : {0.9, 1.1, 1.37, 2.0}) {
    const Mat2 C = l * l * Mat2::Identity();
    const double T_mr = 2 * 0.01 * (1 - std::pow(l, -6)) * (40 + 20 * l * l);
    EXPECT_NEAR(mr.pk2(C)(0, 0), T_mr, 1e-12 * std::abs(T_mr));
    EXPECT_NEAR(mr.pk2(C)(1, 1), T_mr, 1e-12 * std::abs(T_mr));
    EXPECT_NEAR(mr.pk2(C)(0, 1), 0.0, 1e-15);
    EXPECT_NEAR(mr.equibiaxial_tension(l), T_mr, 1e-14 * std::abs(T_mr));
    const double T_nh = 0.45 / (3 * l * l) * (l * l - std::pow(l, -4));
    EXPECT_NEAR(nh.pk2(C)(0, 0), T_nh, 1e-12 * std::abs(T_nh));
    EXPECT_NEAR(nh.equibiaxial_tension(l), T_nh, 1e-14 * std::abs(T_nh));
  }
}

// Unequal biaxial stretch l1 = 1.3, l2 = 0.9 of the neo-Hookean membrane, rotated in 3-D:
// principal tension T1 = (Eh / (3 l1 l2)) (l1^2 - 1/(l1^2 l2^2)) along the rotated e1 (NUMERICS §3.4).
TEST(MembraneLaw, NeoHookeanBiaxialPrincipalTension) {
  const double Eh = 0.45, l1 = 1.3, l2 = 0.9;
  const MembraneNeoHookean nh{Eh};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Mat32 F0 = Mat32::Zero();
  F0(0, 0) = l1;
  F0(1, 1) = l2;
  const Mat32 F = R * F0;
  const Mat3 T = cauchy_tension(nh, F);
  const Vec3 e1 = R.col(0), e2 = R.col(1), n = R.col(2);
  const double T1 = Eh / (3 * l1 * l2) * (l1 * l1 - 1 / (l1 * l1 * l2 * l2));
  const double T2 = Eh / (3 * l1 * l2) * (l2 * l2 - 1 / (l1 * l1 * l2 * l2));
  EXPECT_NEAR(e1.dot(T * e1), T1, 1e-13);
  EXPECT_NEAR(e2.dot(T * e2), T2, 1e-13);
  EXPECT_NEAR(e1.dot(T * e2), 0.0, 1e-13);
  EXPECT_NEAR((T * n).norm(), 0.0, 1e-13);  // no normal component
}

TEST(TriangleMembrane, NodalForcesMatchEnergyGradient) {
  SurfaceMesh ref;
  ref.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0.2), Vec3(0.3, 0.8, -0.1), Vec3(1.1, 0.9, 0.3)};
  ref.triangles = {{0, 1, 2}, {1, 3, 2}};
  const TriangleMembrane tm(ref);
  const MembraneMooneyRivlin mr{0.7, 0.3, 0.1};
  const MembraneNeoHookean nh{0.45};
  std::vector<Vec3> x = {Vec3(0.1, 0.0, 0.05), Vec3(1.2, 0.1, 0.0), Vec3(0.35, 0.9, 0.2), Vec3(1.3, 1.1, 0.6)};
  auto check = [&](const auto& law) {
    std::vector<Vec3> f(x.size(), Vec3::Zero());
    tm.add_forces(law, x, f);
    double err = 0, scale = 0;
    for (std::size_t n = 0; n < x.size(); ++n)
      for (int r = 0; r < 3; ++r) {
        auto xp = x, xm = x;
        xp[n][r] += 1e-6;
        xm[n][r] -= 1e-6;
        const double g = -(tm.energy(law, xp) - tm.energy(law, xm)) / 2e-6;
        err = std::max(err, std::abs(g - f[n][r]));
        scale = std::max(scale, std::abs(g));
      }
    return err / scale;
  };
  const double e_mr = check(mr), e_nh = check(nh);
  std::printf("triangle nodal force vs -dE/dx, relative: MR %.2e, NH %.2e\n", e_mr, e_nh);
  EXPECT_LT(e_mr, 1e-6);
  EXPECT_LT(e_nh, 1e-6);
  // Rigid motion: no force.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
  std::vector<Vec3> xr;
  for (const Vec3& X : ref.vertices) xr.push_back(R * X + Vec3(3, 4, 5));
  std::vector<Vec3> f(xr.size(), Vec3::Zero());
  tm.add_forces(mr, xr, f);
  for (const Vec3& fi : f) EXPECT_LT(fi.norm(), 1e-13);
}

namespace {
// -grad of the total area, by central differences (step 1e-6).
std::vector<Vec3> minus_area_gradient(const SurfaceMesh& m, const std::vector<Vec3>& x) {
  std::vector<Vec3> g(x.size());
  for (std::size_t n = 0; n < x.size(); ++n)
    for (int r = 0; r < 3; ++r) {
      auto xp = x, xm = x;
      xp[n][r] += 1e-6;
      xm[n][r] -= 1e-6;
      g[n][r] = -(surface_area(xp, m.triangles) - surface_area(xm, m.triangles)) / 2e-6;
    }
  return g;
}
}  // namespace

// A uniformly stretched sphere (x = l X): every edge has stretch l, T uniform, and both the
// edge model (Resolution A) and the CST membrane (Resolution B, equibiaxial in every triangle)
// must give f = -T grad(A). Tolerance 1e-6 relative (FD area gradient).
TEST(EdgeMembrane, UniformStretchGivesMinusTGradA) {
  const MembraneMooneyRivlin law{40.0, 20.0, 0.01};
  const double l = 1.25;
  for (int freq : {1, 4}) {
    const SurfaceMesh m = icosphere(freq, 1.0);
    std::vector<Vec3> x;
    for (const Vec3& X : m.vertices) x.push_back(l * X);
    const double T = law.equibiaxial_tension(l);
    const auto g = minus_area_gradient(m, x);
    std::vector<Vec3> fe(x.size(), Vec3::Zero()), ft(x.size(), Vec3::Zero());
    EdgeMembrane(m).add_forces(law, x, fe);
    TriangleMembrane(m).add_forces(law, x, ft);
    double err_e = 0, err_t = 0, scale = 0, tang = 0;
    Vec3 total = Vec3::Zero();
    for (std::size_t n = 0; n < x.size(); ++n) {
      scale = std::max(scale, T * g[n].norm());
      err_e = std::max(err_e, (fe[n] - T * g[n]).norm());
      err_t = std::max(err_t, (ft[n] - T * g[n]).norm());
      const Vec3 nrm = x[n].normalized();
      tang = std::max(tang, (fe[n] - fe[n].dot(nrm) * nrm).norm() / fe[n].norm());
      total += fe[n];
    }
    std::printf("freq %d (%zu tris): |f_edge + T gradA| %.2e, |f_CST + T gradA| %.2e (rel), "
                "max tangential/|f| %.2e\n",
                freq, m.triangles.size(), err_e / scale, err_t / scale, tang);
    EXPECT_LT(err_e / scale, 1e-6);
    EXPECT_LT(err_t / scale, 1e-6);
    EXPECT_LT(total.norm(), 1e-12 * scale * x.size());
    if (freq == 1) {
      EXPECT_LT(tang, 1e-12);  // icosahedron: all vertices equivalent
    }
  }
}

TEST(Surface, SphereAndBoxGeometry) {
  const SurfaceMesh s = icosphere(7, 2.0);
  EXPECT_EQ(s.triangles.size(), 980u);
  EXPECT_EQ(s.vertices.size(), 492u);
  const double V = enclosed_volume(s.vertices, s.triangles);
  EXPECT_NEAR(V, 4.0 / 3.0 * M_PI * 8.0, 0.02 * V);
  EXPECT_GT(V, 0.0);
  EXPECT_NEAR(winding_number(s.vertices, s.triangles, Vec3(0.3, -0.2, 0.5)), 1.0, 1e-10);
  EXPECT_NEAR(winding_number(s.vertices, s.triangles, Vec3(3.0, 0.0, 0.0)), 0.0, 1e-10);
  const SurfaceMesh b = box_surface(Vec3(0, 0, 0), Vec3(1, 2, 3), 2);
  EXPECT_EQ(b.triangles.size(), 48u);
  EXPECT_NEAR(enclosed_volume(b.vertices, b.triangles), 6.0, 1e-12);
  EXPECT_NEAR(surface_area(b.vertices, b.triangles), 22.0, 1e-12);
  EXPECT_NEAR(winding_number(b.vertices, b.triangles, Vec3(0.5, 1.9, 0.1)), 1.0, 1e-10);
  // Pressure load = p dV/dx: sum of forces is zero, virial sum x.f = 3 p V.
  std::vector<Vec3> f(s.vertices.size(), Vec3::Zero());
  add_pressure_forces(s.vertices, s.triangles, 2.0, f);
  Vec3 sum = Vec3::Zero();
  double virial = 0;
  for (std::size_t i = 0; i < f.size(); ++i) sum += f[i], virial += s.vertices[i].dot(f[i]);
  EXPECT_LT(sum.norm(), 1e-12);
  EXPECT_NEAR(virial, 3 * 2.0 * V, 1e-10 * V);
}
