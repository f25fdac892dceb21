#include "grid/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hibmpm {

namespace {

std::array<std::array<Field, 3>, 3> make_fields(const Grid& g, const char* stem) {
  auto f = [&](int l, int m) { return Field(g, fmt::format("{}{}{}", stem, l, m)); };
  return {{{f(0, 0), f(0, 1), f(0, 2)}, {f(1, 0), f(1, 1), f(1, 2)}, {f(2, 0), f(2, 1), f(2, 2)}}};
}

// Centroid of the cell whose lowest node is (i,j,k).
Vec3 cell_centroid(const Grid& g, int i, int j, int k) {
  Vec3 c = Vec3::Zero();
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) c += g.x(i + di, j + dj, k + dk);
  return c / 8.0;
}

// Area vector of the face between p and p + e_l: corners are the centroids of
// the four cells sharing that face, ordered (-m,-n), (+m,-n), (+m,+n), (-m,+n)
// for the cyclic triple (l, m, n), so S points along +xi^l.
Vec3 face_vector(const Grid& g, int l, const Int3& p) {
  const int m = (l + 1) % 3, n = (l + 2) % 3;
  auto corner = [&](int sm, int sn) {
    Int3 q = p;
    q[m] -= sm < 0 ? 1 : 0;
    q[n] -= sn < 0 ? 1 : 0;
    return cell_centroid(g, q[0], q[1], q[2]);
  };
  const Vec3 a = corner(-1, -1), b = corner(+1, -1), c = corner(+1, +1), d = corner(-1, +1);
  return 0.5 * (c - a).cross(d - b);
}

Vec3 face_centroid(const Grid& g, int l, const Int3& p) {
  const int m = (l + 1) % 3, n = (l + 2) % 3;
  Vec3 s = Vec3::Zero();
  for (int sm = 0; sm < 2; ++sm)
    for (int sn = 0; sn < 2; ++sn) {
      Int3 q = p;
      q[m] -= sm;
      q[n] -= sn;
      s += cell_centroid(g, q[0], q[1], q[2]);
    }
  return s / 4.0;
}

// Whether every face of every rank, over the faces the flux kernels read, has
// S^l parallel to e_l and no off-diagonal g^{rl}. Collective.
bool faces_are_axis_normal(const Grid& g, const std::array<std::array<Field, 3>, 3>& area,
                           const std::array<std::array<Field, 3>, 3>& metric) {
  constexpr double tol = 1e-12;
  int ok = 1;
  for (int l = 0; l < 3; ++l) {
    const int a = (l + 1) % 3, b = (l + 2) % 3;
    Box box = g.ghosted().shrunk(1, 1);
    box.hi[l] -= 1;
    for_each(box, [&](int i, int j, int k) {
      const double sl = std::fabs(area[l][l](i, j, k)), gl = std::fabs(metric[l][l](i, j, k));
      if (std::fabs(area[l][a](i, j, k)) > tol * sl || std::fabs(area[l][b](i, j, k)) > tol * sl ||
          std::fabs(metric[l][a](i, j, k)) > tol * gl || std::fabs(metric[l][b](i, j, k)) > tol * gl)
        ok = 0;
    });
  }
  MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, g.comm());
  return ok != 0;
}

// The faces and nodes the flux kernels read: those of the interior nodes, and along l also the
// face below the first of them.
Box kernel_box(const Grid& g, int l) {
  Box b = interior_box(g);
  if (l >= 0) b.lo[l] -= 1;
  return b;
}

// Metrics::uniform. The constants are the global largest values, the same on any rank count.
bool faces_are_uniform(const Grid& g, Metrics& m) {
  constexpr double tol = 1e-12;
  // Per direction l: largest and -smallest S^l_l and g^{ll}/J; then the volume's (index 3).
  std::array<double, 16> ext;
  ext.fill(-std::numeric_limits<double>::infinity());
  const auto take = [&](int slot, double x) {
    ext[slot] = std::max(ext[slot], x);
    ext[slot + 1] = std::max(ext[slot + 1], -x);
  };
  for (int l = 0; l < 3; ++l)
    for_each(kernel_box(g, l), [&](int i, int j, int k) {
      take(4 * l, m.face_area[l][l](i, j, k));
      take(4 * l + 2, m.face_g[l][l](i, j, k));
    });
  for_each(kernel_box(g, -1), [&](int i, int j, int k) { take(12, m.volume(i, j, k)); });
  MPI_Allreduce(MPI_IN_PLACE, ext.data(), int(ext.size()), MPI_DOUBLE, MPI_MAX, g.comm());
  const auto constant = [&](int slot, double& value) {
    const double hi = ext[slot], lo = -ext[slot + 1];
    value = hi;
    return std::isfinite(hi) && std::isfinite(lo) && hi - lo <= tol * std::fabs(hi);
  };
  bool ok = constant(12, m.uniform_volume);
  for (int l = 0; l < 3; ++l) ok = constant(4 * l, m.uniform_area[l]) && constant(4 * l + 2, m.uniform_g[l]) && ok;
  return ok;
}

}  // namespace

Metrics::Metrics(const Grid& g)
    : face_area(make_fields(g, "S")),
      face_g(make_fields(g, "G")),
      node_area(make_fields(g, "A")),
      volume(g, "volume") {
  const Box& gh = g.ghosted();
  // Face vectors need the cells on both sides of the face in the two
  // transverse directions and one cell ahead in l.
  for (int l = 0; l < 3; ++l) {
    Box b = gh.shrunk(1, 1);
    b.lo[l] = gh.lo[l];
    for_each(b, [&](int i, int j, int k) {
      const Vec3 s = face_vector(g, l, {i, j, k});
      for (int m = 0; m < 3; ++m) face_area[l][m](i, j, k) = s[m];
    });
  }
  // Nodes whose six faces are available.
  const Box nodes = gh.shrunk(1, 1);
  for_each(nodes, [&](int i, int j, int k) {
    double v = 0.0;
    for (int l = 0; l < 3; ++l) {
      Int3 lo{i, j, k};
      lo[l] -= 1;
      Vec3 sp, sm;
      for (int m = 0; m < 3; ++m) {
        sp[m] = face_area[l][m](i, j, k);
        sm[m] = face_area[l][m](lo[0], lo[1], lo[2]);
        node_area[l][m](i, j, k) = 0.5 * (sp[m] + sm[m]);
      }
      v += face_centroid(g, l, {i, j, k}).dot(sp) - face_centroid(g, l, lo).dot(sm);
    }
    volume(i, j, k) = v / 3.0;
  });
  // g^{rl}/J at faces, with the transverse vectors averaged from the two nodes.
  for (int l = 0; l < 3; ++l) {
    Box b = gh.shrunk(1, 1);
    b.hi[l] -= 1;
    for_each(b, [&](int i, int j, int k) {
      Int3 q{i, j, k};
      q[l] += 1;
      const double vf = 0.5 * (volume(i, j, k) + volume(q[0], q[1], q[2]));
      Vec3 sl;
      for (int m = 0; m < 3; ++m) sl[m] = face_area[l][m](i, j, k);
      for (int r = 0; r < 3; ++r) {
        Vec3 sr;
        if (r == l) {
          sr = sl;
        } else {
          for (int m = 0; m < 3; ++m)
            sr[m] = 0.5 * (node_area[r][m](i, j, k) + node_area[r][m](q[0], q[1], q[2]));
        }
        face_g[l][r](i, j, k) = sl.dot(sr) / vf;
      }
    });
  }
  rectilinear = faces_are_axis_normal(g, face_area, face_g);
  uniform = rectilinear && faces_are_uniform(g, *this);
}

double Metrics::gcl_defect() const {
  const Grid& g = volume.grid();
  double worst = 0.0;
  for_each(g.owned(), [&](int i, int j, int k) {
    Vec3 sum = Vec3::Zero();
    double mag = 0.0;
    for (int l = 0; l < 3; ++l) {
      Int3 lo{i, j, k};
      lo[l] -= 1;
      Vec3 sp, sm;
      for (int m = 0; m < 3; ++m) {
        sp[m] = face_area[l][m](i, j, k);
        sm[m] = face_area[l][m](lo[0], lo[1], lo[2]);
      }
      sum += sp - sm;
      mag += sp.norm() + sm.norm();
    }
    worst = std::max(worst, sum.norm() / mag);
  });
  double all = 0.0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, g.comm());
  return all;
}

}  // namespace hibmpm
