// Metrics: exact on a uniform Cartesian grid, conservative (discrete GCL) on
// an arbitrarily perturbed grid, second-order accurate on a smooth mapping.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "grid/generators.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {
namespace {

Vec3 get(const std::array<Field, 3>& f, int i, int j, int k) {
  return {f[0](i, j, k), f[1](i, j, k), f[2](i, j, k)};
}

Int3 shifted(Int3 p, int l, int by) {
  p[l] += by;
  return p;
}

// Box [0, L] with every node not on a non-periodic boundary moved by up to
// ±20% of the spacing in each coordinate; the offsets come from a fixed seed
// in natural order, so the grid does not depend on the call order of the map.
GridRecipe perturbed_box(const Int3& n, const std::array<bool, 3>& periodic, unsigned seed) {
  const Vec3 length(1.0, 1.5, 0.75);
  GridRecipe r = cartesian_grid(n, Vec3::Zero(), length, periodic);
  Vec3 h;
  for (int d = 0; d < 3; ++d) h[d] = length[d] / (periodic[d] ? n[d] : n[d] - 1);
  auto offset = std::make_shared<std::vector<Vec3>>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int idx[3] = {i, j, k};
        bool inside = true;
        for (int d = 0; d < 3; ++d) inside = inside && (periodic[d] || (idx[d] > 0 && idx[d] < n[d] - 1));
        const Vec3 o(u(rng) * h[0], u(rng) * h[1], u(rng) * h[2]);
        offset->push_back(inside ? o : Vec3::Zero());
      }
  r.map = [base = r.map, offset, n](int i, int j, int k) {
    return Vec3(base(i, j, k) + (*offset)[(std::size_t(k) * n[1] + j) * n[0] + i]);
  };
  return r;
}

TEST(Metrics, UniformCartesianGridGivesCellSizes) {
  const Int3 n{6, 5, 4};
  const Vec3 lo(-1.0, 0.0, 2.0), hi(0.5, 2.0, 3.5);
  const GridRecipe r = cartesian_grid(n, lo, hi, {false, false, false});
  const Grid g(PETSC_COMM_SELF, r.layout, r.map);
  const Metrics m(g);
  const Vec3 h((hi - lo).array() / Vec3(n[0] - 1, n[1] - 1, n[2] - 1).array());
  const Vec3 area(h[1] * h[2], h[0] * h[2], h[0] * h[1]);
  constexpr double tol = 1e-14;  // relative to the nonzero entry
  for_each(g.owned(), [&](int i, int j, int k) {
    EXPECT_NEAR(m.volume(i, j, k), h.prod(), tol * h.prod());
    for (int l = 0; l < 3; ++l) {
      const Vec3 s = area[l] * Vec3::Unit(l);
      EXPECT_LE((get(m.face_area[l], i, j, k) - s).norm(), tol * area[l]) << "face " << l << " at " << i << j << k;
      EXPECT_LE((get(m.node_area[l], i, j, k) - s).norm(), tol * area[l]) << "node " << l << " at " << i << j << k;
      for (int q = 0; q < 3; ++q) {
        const double gl = area[l] / h[l];  // g^{ll}/J = (dy dz)^2 / (dx dy dz) for l = x
        EXPECT_NEAR(m.face_g[l][q](i, j, k), q == l ? gl : 0.0, tol * gl) << l << q << " at " << i << j << k;
      }
    }
  });
  // The constants the uniform kernels read instead of the fields.
  ASSERT_TRUE(m.uniform);
  EXPECT_NEAR(m.uniform_volume, h.prod(), tol * h.prod());
  for (int l = 0; l < 3; ++l) {
    EXPECT_NEAR(m.uniform_area[l], area[l], tol * area[l]);
    EXPECT_NEAR(m.uniform_g[l], area[l] / h[l], tol * area[l] / h[l]);
  }
}

// Stretching one direction leaves the grid rectilinear but not uniform, in that direction's faces
// or volumes alone as much as in all.
TEST(Metrics, StretchedGridIsRectilinearButNotUniform) {
  GridRecipe r = cartesian_grid({9, 8, 7}, Vec3(0, 0, 0), Vec3(1, 1, 1), {false, true, false});
  const Grid even(PETSC_COMM_WORLD, r.layout, r.map);
  EXPECT_TRUE(Metrics(even).uniform);
  const auto base = r.map;
  r.map = [=](int i, int j, int k) {
    Vec3 x = base(i, j, k);
    x[2] = x[2] * x[2];  // cells grow along z
    return x;
  };
  const Grid stretched(PETSC_COMM_WORLD, r.layout, r.map);
  const Metrics m(stretched);
  EXPECT_TRUE(m.rectilinear);
  EXPECT_FALSE(m.uniform);
}

TEST(Metrics, PerturbedGridConservesUniformFlow) {
  const Int3 n{9, 8, 7};
  const GridRecipe r = perturbed_box(n, {false, false, false}, 20240611u);
  const Grid g(PETSC_COMM_SELF, r.layout, r.map);
  const Metrics m(g);
  EXPECT_LT(m.gcl_defect(), 1e-13);

  // Divergence of a uniform flow: sum over the six faces of S.v, relative to
  // the sum of |S.v|, which is zero to round-off when the faces close.
  const Vec3 v(0.3, -1.1, 0.7);
  double worst = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    double div = 0.0, scale = 0.0;
    for (int l = 0; l < 3; ++l) {
      const Int3 lo = shifted({i, j, k}, l, -1);
      const double up = get(m.face_area[l], i, j, k).dot(v), down = get(m.face_area[l], lo[0], lo[1], lo[2]).dot(v);
      div += up - down;
      scale += std::abs(up) + std::abs(down);
    }
    worst = std::max(worst, std::abs(div) / scale);
    EXPECT_GT(m.volume(i, j, k), 0.0) << "at " << i << " " << j << " " << k;
  });
  EXPECT_LT(worst, 1e-13);
}

TEST(Metrics, PeriodicPerturbedDualCellsTileTheDomain) {
  const Int3 n{8, 7, 6};
  const GridRecipe r = perturbed_box(n, {true, true, true}, 7u);
  const Grid g(PETSC_COMM_SELF, r.layout, r.map);
  const Metrics m(g);
  EXPECT_LT(m.gcl_defect(), 1e-13);
  double total = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    EXPECT_GT(m.volume(i, j, k), 0.0) << "at " << i << " " << j << " " << k;
    total += m.volume(i, j, k);
  });
  const double domain = 1.0 * 1.5 * 0.75;
  EXPECT_NEAR(total, domain, 1e-12 * domain);
}

// ---- second-order accuracy on a smooth, non-orthogonal, periodic mapping ----

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kShear = 0.05;    // amplitude of the cross terms (non-orthogonality)
constexpr double kStretch = 0.04;  // amplitude of the along-axis stretching

// x(xi) on the unit cube, periodic with period 1 in every xi (shift e_d).
Vec3 smooth_map(const Vec3& s) {
  Vec3 x;
  for (int d = 0; d < 3; ++d) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    x[d] = s[d] + kShear * std::sin(kTwoPi * s[a]) * std::sin(kTwoPi * s[b]) + kStretch * std::sin(kTwoPi * s[d]);
  }
  return x;
}

// Columns dx/dxi^l of the mapping above.
Eigen::Matrix3d smooth_jacobian(const Vec3& s) {
  Eigen::Matrix3d m;
  for (int d = 0; d < 3; ++d) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    m(d, d) = 1.0 + kTwoPi * kStretch * std::cos(kTwoPi * s[d]);
    m(d, a) = kTwoPi * kShear * std::cos(kTwoPi * s[a]) * std::sin(kTwoPi * s[b]);
    m(d, b) = kTwoPi * kShear * std::sin(kTwoPi * s[a]) * std::cos(kTwoPi * s[b]);
  }
  return m;
}

// Analytic metrics in index units (xi = index / N): the area vector of
// direction l is dx/di^m x dx/di^n, the volume the determinant, and
// g^{rl}/J = (a^r . a^l) / det.
struct Exact {
  Eigen::Matrix3d area;  // column l: the area vector of direction l
  double volume;
};
Exact exact_metrics(const Vec3& index, int n) {
  const Eigen::Matrix3d m = smooth_jacobian(index / n) / n;
  Exact e;
  for (int l = 0; l < 3; ++l) e.area.col(l) = m.col((l + 1) % 3).cross(m.col((l + 2) % 3));
  e.volume = m.determinant();
  return e;
}

// Max error over the grid relative to the max analytic magnitude, per quantity.
constexpr int kFaceArea = 0, kNodeArea = 1, kVolume = 2, kFaceG = 3;
constexpr const char* kQuantity[4] = {"face_area", "node_area", "volume", "face_g"};
using Errors = std::array<double, 4>;

Errors smooth_map_errors(int n) {
  GridLayout layout;
  layout.n = {n, n, n};
  layout.periodic = {true, true, true};
  for (int d = 0; d < 3; ++d) layout.period_shift[d] = Vec3::Unit(d);
  const Grid g(PETSC_COMM_SELF, layout, [n](int i, int j, int k) { return smooth_map(Vec3(i, j, k) / n); });
  const Metrics m(g);
  Errors err{}, mag{};
  auto track = [&](int q, double e, double a) {
    err[q] = std::max(err[q], e);
    mag[q] = std::max(mag[q], std::abs(a));
  };
  for_each(g.owned(), [&](int i, int j, int k) {
    const Vec3 p(i, j, k);
    const Exact node = exact_metrics(p, n);
    track(kVolume, std::abs(m.volume(i, j, k) - node.volume), node.volume);
    for (int l = 0; l < 3; ++l) {
      track(kNodeArea, (get(m.node_area[l], i, j, k) - node.area.col(l)).norm(), node.area.col(l).norm());
      const Exact face = exact_metrics(p + 0.5 * Vec3::Unit(l), n);
      track(kFaceArea, (get(m.face_area[l], i, j, k) - face.area.col(l)).norm(), face.area.col(l).norm());
      for (int r = 0; r < 3; ++r) {
        const double gl = face.area.col(r).dot(face.area.col(l)) / face.volume;
        track(kFaceG, std::abs(m.face_g[l][r](i, j, k) - gl), gl);
      }
    }
  });
  for (int q = 0; q < 4; ++q) err[q] /= mag[q];
  return err;
}

TEST(Metrics, SmoothNonOrthogonalMappingConvergesAtSecondOrder) {
  const int sizes[3] = {16, 32, 64};
  Errors e[3];
  for (int s = 0; s < 3; ++s) e[s] = smooth_map_errors(sizes[s]);
  for (int q = 0; q < 4; ++q)
    for (int s = 0; s + 1 < 3; ++s) {
      const double order = std::log2(e[s][q] / e[s + 1][q]);
      std::cout << kQuantity[q] << ": N=" << sizes[s] << " error " << e[s][q] << ", N=" << sizes[s + 1] << " error "
                << e[s + 1][q] << ", observed order " << order << "\n";
      // face_g averages node vectors over a wider stencil and is still
      // pre-asymptotic on the coarse pair (1.85 observed there).
      EXPECT_GE(order, s == 0 ? 1.8 : 1.9) << kQuantity[q] << " between N=" << sizes[s] << " and N=" << sizes[s + 1];
    }
}

}  // namespace
}  // namespace hibmpm
