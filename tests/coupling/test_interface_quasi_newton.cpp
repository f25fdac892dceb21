// IQN-ILS (coupling/interface_quasi_newton.hpp) on the kind of fixed point a light membrane
// gives the strong scheme: G(x) = b - A x with several eigenvalues of A above 1 (the plain
// iteration diverges along each) and a spread no single relaxation factor covers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/fsi.hpp"
#include "coupling/interface_quasi_newton.hpp"

namespace hibmpm {
namespace {

constexpr int kN = 12;
using Vec = std::vector<double>;

// A = H diag(lambda) H, lambda = 0.1 ... 50, with the Householder reflection H = I - 2 v v^T / |v|^2
// (orthogonal and symmetric), so that (I + A)^-1 = H (I + diag)^-1 H is known exactly.
struct Spread {
  Vec v, lambda;
  Spread() : v(kN), lambda(kN) {
    for (int i = 0; i < kN; ++i)
      v[i] = std::sin(1.0 + 3.0 * i), lambda[i] = 0.1 * std::pow(500.0, double(i) / (kN - 1));
  }
  Vec reflect(const Vec& x) const {
    double vx = 0.0, vv = 0.0;
    for (int i = 0; i < kN; ++i) vx += v[i] * x[i], vv += v[i] * v[i];
    Vec y(kN);
    for (int i = 0; i < kN; ++i) y[i] = x[i] - 2.0 * v[i] * vx / vv;
    return y;
  }
  // G(x) = b - A x - cubic x^3 (elementwise cube).
  Vec G(const Vec& b, const Vec& x, double cubic) const {
    Vec y = reflect(x);
    for (int i = 0; i < kN; ++i) y[i] *= lambda[i];
    y = reflect(y);
    for (int i = 0; i < kN; ++i) y[i] = b[i] - y[i] - cubic * x[i] * x[i] * x[i];
    return y;
  }
  Vec solve_linear(const Vec& b) const {
    Vec y = reflect(b);
    for (int i = 0; i < kN; ++i) y[i] /= 1.0 + lambda[i];
    return reflect(y);
  }
};

double residual(const std::vector<double>& x, const std::vector<double>& g) {
  double s = 0.0;
  for (int i = 0; i < kN; ++i) s += (g[i] - x[i]) * (g[i] - x[i]);
  return std::sqrt(s);
}

// IQN-ILS from x until |G(x) - x| < tol or cap iterations; returns the iterations taken.
int iterate(InterfaceQuasiNewton& iqn, const Spread& sp, const Vec& b, double cubic, double tol, int cap, Vec& x) {
  int it = 0;
  for (; it < cap; ++it) {
    const Vec g = sp.G(b, x, cubic);
    if (residual(x, g) < tol) break;
    x = iqn.next(x, g);
  }
  return it;
}

TEST(InterfaceQuasiNewton, SolvesALinearFixedPointWithManyUnstableModesInNPlusOneIterations) {
  const Spread sp;
  Vec b(kN);
  for (int i = 0; i < kN; ++i) b[i] = std::cos(0.3 * i);
  const Vec exact = sp.solve_linear(b);
  InterfaceQuasiNewton iqn(0.5);
  std::vector<double> x(kN, 0.0);
  const int it = iterate(iqn, sp, b, 0.0, 1e-11, 40, x);
  // Aitken on the same map, for the record: one factor for eigenvalues 0.1 ... 50.
  AitkenRelaxation aitken(0.5);
  std::vector<double> y(kN, 0.0);
  double aitken_res = 0.0;
  for (int k = 0; k < 40; ++k) {
    const std::vector<double> g = sp.G(b, y, 0.0);
    std::vector<double> r(kN);
    for (int i = 0; i < kN; ++i) r[i] = g[i] - y[i];
    aitken_res = residual(y, g);
    const double w = aitken.factor(r);
    for (int i = 0; i < kN; ++i) y[i] += w * r[i];
  }
  std::printf("IQN-ILS: %d iterations; Aitken after 40: residual %.2e\n", it, aitken_res);
  EXPECT_LE(it, kN + 2);
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(x[i], exact[i], 1e-9);
}

TEST(InterfaceQuasiNewton, ConvergesOnANonlinearMapAndRestartsCleanly) {
  const Spread sp;
  Vec b(kN);
  for (int i = 0; i < kN; ++i) b[i] = 0.5 + 0.1 * i;
  InterfaceQuasiNewton iqn(0.5);
  int first = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass must not see the first's columns
    iqn.restart();
    EXPECT_EQ(iqn.columns(), 0);
    std::vector<double> x(kN, 0.0);
    const int it = iterate(iqn, sp, b, 0.05, 1e-10, 60, x);
    std::printf("nonlinear pass %d: %d iterations\n", pass, it);
    EXPECT_LT(it, 40);
    if (pass == 0)
      first = it;
    else
      EXPECT_EQ(it, first);
  }
}

}  // namespace
}  // namespace hibmpm
