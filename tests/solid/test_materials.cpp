// Volumetric constitutive laws (NUMERICS §3.5): hand calculations, zero stress at rest,
// objectivity, and sigma = J^-1 (dW/dF) F^T by central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "solid/materials.hpp"

using namespace hibmpm;

namespace {
Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}
Mat3 random_F(std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Mat3 F = Mat3::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F(i, j) += amp * u(rng);
  return F;
}
// sigma from the energy: J^-1 (dW/dF) F^T with central differences, step 1e-6.
template <class M>
Mat3 fd_cauchy(const M& m, const Mat3& F) {
  const double h = 1e-6;
  Mat3 P;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      Mat3 Fp = F, Fm = F;
      Fp(a, b) += h;
      Fm(a, b) -= h;
      P(a, b) = (m.energy(Fp) - m.energy(Fm)) / (2 * h);
    }
  return P * F.transpose() / F.determinant();
}
double rel_err(const Mat3& a, const Mat3& b) { return (a - b).norm() / b.norm(); }
}  // namespace

TEST(Materials, ZeroStressAtRest) {
  const MooneyRivlin mr{0.7, 0.3, 50.0};
  const NeoHookean nh{0.7, 50.0};
  EXPECT_LT(mr.cauchy_stress(Mat3::Identity()).norm(), 1e-14);
  EXPECT_LT(nh.cauchy_stress(Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(mr.energy(Mat3::Identity()), 0.0, 1e-14);
  // A pure rotation is stress free too.
  std::mt19937 rng(7);
  const Mat3 R = random_rotation(rng);
  EXPECT_LT(mr.cauchy_stress(R).norm(), 1e-12);
}

// Simple shear F = I + g e1 (x) e2 (J = 1). Incompressible Mooney-Rivlin by hand
// (sigma = -p I + 2 c1 B - 2 c2 B^-1, B = [[1+g^2, g, 0], [g, 1, 0], [0, 0, 1]]):
//   sigma12 = 2 (c1 + c2) g,  sigma11 - sigma22 = 2 (c1 + c2) g^2,  sigma22 - sigma33 = -2 c2 g^2,
// and since J = 1 the penalty term vanishes and the formula's sigma is trace free.
TEST(Materials, MooneyRivlinSimpleShearByHand) {
  const double c1 = 0.7, c2 = 0.3, g = 0.4;
  const MooneyRivlin mr{c1, c2, 1000.0};
  Mat3 F = Mat3::Identity();
  F(0, 1) = g;
  const Mat3 s = mr.cauchy_stress(F);
  EXPECT_NEAR(s(0, 1), 2 * (c1 + c2) * g, 1e-13);
  EXPECT_NEAR(s(1, 0), 2 * (c1 + c2) * g, 1e-13);
  EXPECT_NEAR(s(0, 0) - s(1, 1), 2 * (c1 + c2) * g * g, 1e-13);
  EXPECT_NEAR(s(1, 1) - s(2, 2), -2 * c2 * g * g, 1e-13);
  EXPECT_NEAR(s.trace(), 0.0, 1e-13);
  EXPECT_NEAR(s(0, 2), 0.0, 1e-14);
  EXPECT_NEAR(s(1, 2), 0.0, 1e-14);
}

// Uniaxial stretch F = diag(l, 1, 1) of the compressible neo-Hookean law, by hand:
// J = l, Bbar = l^(-2/3) diag(l^2, 1, 1), dev Bbar = l^(-2/3) (l^2 - 1)/3 diag(2, -1, -1), so
//   sigma11 = (2 c1 / l) l^(-2/3) (2/3)(l^2 - 1) + k (l - 1),
//   sigma22 = sigma33 = -(2 c1 / l) l^(-2/3) (1/3)(l^2 - 1) + k (l - 1).
TEST(Materials, NeoHookeanUniaxialByHand) {
  const double c1 = 0.7, k = 5.0, l = 1.2;
  const NeoHookean nh{c1, k};
  const Mat3 F = Eigen::Vector3d(l, 1, 1).asDiagonal();
  const Mat3 s = nh.cauchy_stress(F);
  const double dev = 2 * c1 / l * std::pow(l, -2.0 / 3.0) * (l * l - 1) / 3.0;
  EXPECT_NEAR(s(0, 0), 2 * dev + k * (l - 1), 1e-13);
  EXPECT_NEAR(s(1, 1), -dev + k * (l - 1), 1e-13);
  EXPECT_NEAR(s(2, 2), -dev + k * (l - 1), 1e-13);
  EXPECT_NEAR(s(0, 1), 0.0, 1e-14);
  // Mooney-Rivlin with c2 = 0 is the same law.
  EXPECT_LT((MooneyRivlin{c1, 0.0, k}.cauchy_stress(F) - s).norm(), 1e-13);
}

// Equibiaxial stretch F = diag(l, l, 1/l^2) (J = 1), incompressible Mooney-Rivlin by hand:
// sigma11 - sigma33 = 2 c1 (l^2 - l^-4) - 2 c2 (l^-2 - l^4) = 2 (l^2 - l^-4)(c1 + c2 l^2),
// which times h = h0/l^2 is the membrane tension 2 h0 (1 - l^-6)(c1 + c2 l^2) of NUMERICS §3.4.
TEST(Materials, MooneyRivlinEquibiaxialByHand) {
  const double c1 = 0.7, c2 = 0.3, l = 1.3;
  const MooneyRivlin mr{c1, c2, 100.0};
  const Mat3 F = Eigen::Vector3d(l, l, 1 / (l * l)).asDiagonal();
  const Mat3 s = mr.cauchy_stress(F);
  EXPECT_NEAR(s(0, 0) - s(2, 2), 2 * (l * l - std::pow(l, -4)) * (c1 + c2 * l * l), 1e-12);
  EXPECT_NEAR(s(0, 0), s(1, 1), 1e-12);
}

TEST(Materials, Objectivity) {
  std::mt19937 rng(11);
  const MooneyRivlin mr{0.7, 0.3, 50.0};
  const NeoHookean nh{0.7, 50.0};
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = random_F(rng, 0.6);
    const Mat3 R = random_rotation(rng);
    const Mat3 s = mr.cauchy_stress(F);
    EXPECT_LT(rel_err(mr.cauchy_stress(R * F), R * s * R.transpose()), 1e-12);
    const Mat3 sn = nh.cauchy_stress(F);
    EXPECT_LT(rel_err(nh.cauchy_stress(R * F), R * sn * R.transpose()), 1e-12);
    EXPECT_LT((s - s.transpose()).norm(), 1e-12 * s.norm());
  }
}

// Tolerance: 1e-6 relative (central differences with step 1e-6 have truncation ~1e-12 and
// round-off ~1e-10 relative here).
TEST(Materials, CauchyMatchesEnergyDerivative) {
  std::mt19937 rng(3);
  const MooneyRivlin mr{0.7, 0.3, 50.0};
  const NeoHookean nh{0.7, 50.0};
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = random_F(rng, 0.6);
    if (F.determinant() < 0.2) continue;
    worst = std::max(worst, rel_err(mr.cauchy_stress(F), fd_cauchy(mr, F)));
    worst = std::max(worst, rel_err(nh.cauchy_stress(F), fd_cauchy(nh, F)));
  }
  std::printf("worst relative FD mismatch of sigma: %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(Materials, SmallStrainModuli) {
  const NeoHookean nh = neo_hookean_from_young(2.0, 0.3);
  EXPECT_NEAR(nh.shear_modulus(), 2.0 / 2.6, 1e-14);
  EXPECT_NEAR(nh.bulk_modulus(), 2.0 / 1.2, 1e-14);
  // Linearised uniaxial stress in small strain: sigma11 = E eps for uniaxial STRESS; check instead
  // the P-wave modulus from uniaxial STRAIN: sigma11 / eps -> k + 4/3 mu.
  const double eps = 1e-7;
  const Mat3 F = Eigen::Vector3d(1 + eps, 1, 1).asDiagonal();
  EXPECT_NEAR(nh.cauchy_stress(F)(0, 0) / eps, nh.p_wave_modulus(), 1e-5);
}
