// A grid operation gives the same numbers on any number of ranks: metrics and
// a discrete divergence on the distributed grid (PETSC_COMM_WORLD), gathered
// to rank 0, against the same grid built on PETSC_COMM_SELF there. Run by
// CTest on 1 rank and under mpirun on 2 and 4, for decompositions across each
// direction, periodic and not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "grid/generators.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {
namespace {

constexpr Int3 kNodes{13, 11, 10};
constexpr double kLengthZ = 2.0;  // period in z (index k)
constexpr double kPi = std::numbers::pi;

// Deterministic value in [-1, 1] from the node index alone, so every rank
// computes the same coordinates for a node whatever the decomposition.
double hash_unit(int i, int j, int k, int c) {
  std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^ std::uint32_t(k) * 83492791u ^
                    std::uint32_t(c) * 2654435761u;
  h ^= h >> 16;  // avalanche so neighbouring indices give unrelated values
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return 2.0 * h / 4294967295.0 - 1.0;
}

// A sheared box, periodic in k, with interior nodes moved by up to 15% of the
// spacing. ranks: ranks per direction, or {0, 0, 0} for PETSc's choice.
GridRecipe curvilinear_grid(const Int3& ranks) {
  GridRecipe r;
  r.layout.n = kNodes;
  r.layout.periodic = {false, false, true};
  r.layout.period_shift[2] = Vec3(0.0, 0.0, kLengthZ);
  r.layout.ranks = ranks;
  r.map = [](int i, int j, int k) {
    const double s = double(i) / (kNodes[0] - 1), t = double(j) / (kNodes[1] - 1), u = double(k) / kNodes[2];
    Vec3 x(s + 0.2 * t * t, t + 0.1 * s * std::sin(2.0 * kPi * u), kLengthZ * u + 0.05 * std::sin(kPi * s));
    const bool interior = i > 0 && i < kNodes[0] - 1 && j > 0 && j < kNodes[1] - 1;
    if (interior) {
      const Vec3 h(1.0 / (kNodes[0] - 1), 1.0 / (kNodes[1] - 1), kLengthZ / kNodes[2]);
      for (int c = 0; c < 3; ++c) x[c] += 0.15 * h[c] * hash_unit(i, j, k, c);
    }
    return x;
  };
  return r;
}

Vec3 velocity(const Vec3& x) {
  return {std::sin(2.0 * x[0]) + x[1] * x[2], std::cos(x[1]) * x[0], std::exp(0.3 * x[0]) + std::sin(kPi * x[2])};
}

// Natural-order results of the grid operations, on rank 0 only.
struct Results {
  std::vector<double> divergence, volume, cross_metric;
};

// Finite-volume divergence: sum over the faces of S . v_face, with v_face the
// mean of the two nodes, divided by the dual-cell volume.
Results grid_operations(const Grid& g) {
  const Metrics m(g);
  EXPECT_LT(m.gcl_defect(), 1e-13);
  std::array<Field, 3> v{Field(g, "u"), Field(g, "v"), Field(g, "w")};
  // Ghosts beyond non-periodic faces keep the analytic value at the reflected
  // ghost coordinates; the exchange then overwrites the others with the
  // owners' values, as a solver would.
  for_each(g.ghosted(), [&](int i, int j, int k) {
    const Vec3 a = velocity(g.x(i, j, k));
    for (int c = 0; c < 3; ++c) v[c](i, j, k) = a[c];
  });
  Field::exchange({&v[0], &v[1], &v[2]});
  auto vel = [&](const Int3& p) {
    return Vec3(v[0](p[0], p[1], p[2]), v[1](p[0], p[1], p[2]), v[2](p[0], p[1], p[2]));
  };
  auto area = [&](int l, const Int3& p) {
    return Vec3(m.face_area[l][0](p[0], p[1], p[2]), m.face_area[l][1](p[0], p[1], p[2]),
                m.face_area[l][2](p[0], p[1], p[2]));
  };
  Field div(g, "div");
  for_each(g.owned(), [&](int i, int j, int k) {
    const Int3 p{i, j, k};
    double flux = 0.0;
    for (int l = 0; l < 3; ++l) {
      Int3 up = p, down = p;
      ++up[l];
      --down[l];
      flux += area(l, p).dot(0.5 * (vel(p) + vel(up))) - area(l, down).dot(0.5 * (vel(down) + vel(p)));
    }
    div(i, j, k) = flux / m.volume(i, j, k);
  });
  return {div.gather(), m.volume.gather(), m.face_g[2][0].gather()};
}

// Largest |a - b| relative to the largest |b|, broadcast from rank 0.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  if (mpi_rank(PETSC_COMM_WORLD) == 0) {
    double scale = 0.0;
    for (double x : b) scale = std::max(scale, std::abs(x));
    worst = a.size() == b.size() ? 0.0 : 1.0;
    for (std::size_t n = 0; n < std::min(a.size(), b.size()); ++n)
      worst = std::max(worst, std::abs(a[n] - b[n]) / scale);
  }
  MPI_Bcast(&worst, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  return worst;
}

// -1: PETSc chooses the decomposition; d: all ranks split direction d.
Int3 decomposition(int split) {
  if (split < 0) return {0, 0, 0};
  Int3 ranks{1, 1, 1};
  ranks[split] = mpi_size(PETSC_COMM_WORLD);
  return ranks;
}

class Decomposition : public ::testing::TestWithParam<int> {};

TEST_P(Decomposition, GridOperationsMatchTheSerialGrid) {
  const GridRecipe parallel = curvilinear_grid(decomposition(GetParam()));
  const Grid g(PETSC_COMM_WORLD, parallel.layout, parallel.map);
  if (GetParam() >= 0) {
    EXPECT_EQ(g.rank_grid()[GetParam()], mpi_size(PETSC_COMM_WORLD));
  }
  const Results dist = grid_operations(g);

  Results serial;
  if (mpi_rank(PETSC_COMM_WORLD) == 0) {
    const GridRecipe r = curvilinear_grid({0, 0, 0});
    const Grid s(PETSC_COMM_SELF, r.layout, r.map);
    serial = grid_operations(s);
    EXPECT_EQ(dist.divergence.size(), std::size_t(s.node_count()));
  }
  constexpr double tol = 1e-12;  // relative to the largest magnitude of each quantity
  EXPECT_LE(relative_difference(dist.divergence, serial.divergence), tol);
  EXPECT_LE(relative_difference(dist.volume, serial.volume), tol);
  EXPECT_LE(relative_difference(dist.cross_metric, serial.cross_metric), tol);
}

TEST_P(Decomposition, ExchangeFillsNeighbourAndPeriodicGhosts) {
  const Int3 n{9, 8, 8};  // at least 2 nodes a rank on 4 ranks along any direction
  GridRecipe r = cartesian_grid(n, Vec3::Zero(), Vec3(1.0, 1.0, 1.0), {true, false, true});
  r.layout.ranks = decomposition(GetParam());
  const Grid g(PETSC_COMM_WORLD, r.layout, r.map);
  auto natural = [&](int i, int j, int k) { return double((k * n[1] + j) * n[0] + i); };
  Field a(g, "a", -1.0), b(g, "b", -1.0);
  for_each(g.owned(), [&](int i, int j, int k) {
    a(i, j, k) = natural(i, j, k);
    b(i, j, k) = -2.0 * natural(i, j, k);
  });
  Field::exchange({&a, &b});
  // Every ghost inside the domain in the non-periodic direction holds its
  // owner's value exactly (tolerance 0: the values are copied, not computed).
  for_each(g.ghosted(), [&](int i, int j, int k) {
    if (j < 0 || j >= n[1]) {  // beyond a non-periodic face: left to the boundary conditions
      EXPECT_EQ(a(i, j, k), -1.0) << "at " << i << " " << j << " " << k;
      return;
    }
    const int wi = (i + n[0]) % n[0], wk = (k + n[2]) % n[2];
    EXPECT_EQ(a(i, j, k), natural(wi, j, wk)) << "at " << i << " " << j << " " << k;
    EXPECT_EQ(b(i, j, k), -2.0 * natural(wi, j, wk)) << "at " << i << " " << j << " " << k;
  });
}

INSTANTIATE_TEST_SUITE_P(Grid, Decomposition, ::testing::Values(-1, 0, 1, 2));

TEST(Field, ScatterThenGatherRoundTrips) {
  const GridRecipe r = curvilinear_grid({0, 0, 0});
  const Grid g(PETSC_COMM_WORLD, r.layout, r.map);
  const bool root = mpi_rank(PETSC_COMM_WORLD) == 0;
  std::vector<double> natural;
  if (root)
    for (long long n = 0; n < g.node_count(); ++n) natural.push_back(0.25 * double(n) + 1.0);
  Field f(g, "f");
  f.scatter(natural);
  // Owned values land where the natural index says (exact copies: tolerance 0).
  for_each(g.owned(), [&](int i, int j, int k) {
    const double n = double((k * kNodes[1] + j) * kNodes[0] + i);
    EXPECT_EQ(f(i, j, k), 0.25 * n + 1.0) << "at " << i << " " << j << " " << k;
  });
  const std::vector<double> back = f.gather();
  if (root) {
    EXPECT_EQ(back, natural);
  } else {
    EXPECT_TRUE(back.empty());
  }
}

TEST(Field, GatherReturnsOwnedValuesWhateverTheGhostsHold) {
  const Int3 n{8, 7, 6};
  const GridRecipe r = cartesian_grid(n, Vec3::Zero(), Vec3(1.0, 1.0, 1.0), {true, false, true});
  const Grid g(PETSC_COMM_WORLD, r.layout, r.map);
  // On 1 or 2 ranks at least one periodic axis lies whole on each rank, so
  // ghosts wrap onto owned nodes of the same rank; they hold -1, not the
  // owners' values, as after any update of the owned nodes alone.
  Field f(g, "f", -1.0);
  for_each(g.owned(), [&](int i, int j, int k) { f(i, j, k) = double((k * n[1] + j) * n[0] + i); });
  const std::vector<double> back = f.gather();
  if (mpi_rank(PETSC_COMM_WORLD) != 0) return;
  ASSERT_EQ(back.size(), std::size_t(g.node_count()));
  for (std::size_t v = 0; v < back.size(); ++v) EXPECT_EQ(back[v], double(v)) << "natural index " << v;  // exact copies
}

}  // namespace
}  // namespace hibmpm
