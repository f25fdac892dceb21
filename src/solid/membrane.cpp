#include "solid/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace hibmpm {

Mat2 MembraneMooneyRivlin::pk2(const Mat2& C) const {
  const double d = C.determinant(), t = C.trace();
  const Mat2 Ci = C.inverse(), I = Mat2::Identity();
  return 2.0 * h0 * (c1 * (I - Ci / d) + c2 * (d * Ci + I / d - (t / d) * Ci));
}

double MembraneMooneyRivlin::energy(const Mat2& C) const {
  const double d = C.determinant(), t = C.trace();
  return h0 * (c1 * (t + 1.0 / d - 3.0) + c2 * (d + t / d - 3.0));
}

double MembraneMooneyRivlin::equibiaxial_tension(double l) const {
  return 2.0 * h0 * (1.0 - std::pow(l, -6.0)) * (c1 + c2 * l * l);
}

Mat2 MembraneNeoHookean::pk2(const Mat2& C) const {
  return (Eh / 3.0) * (Mat2::Identity() - C.inverse() / C.determinant());
}

double MembraneNeoHookean::energy(const Mat2& C) const { return (Eh / 6.0) * (C.trace() + 1.0 / C.determinant() - 3.0); }

double MembraneNeoHookean::equibiaxial_tension(double l) const {
  return Eh / (3.0 * l * l) * (l * l - std::pow(l, -4.0));
}

TriangleMembrane::TriangleMembrane(const SurfaceMesh& ref) : tris_(ref.triangles) {
  dm_inv_.reserve(tris_.size());
  a0_.reserve(tris_.size());
  for (const Tri& v : tris_) {
    const Vec3 E1 = ref.vertices[v[1]] - ref.vertices[v[0]];
    const Vec3 E2 = ref.vertices[v[2]] - ref.vertices[v[0]];
    // Local orthonormal in-plane frame: e1 along the first edge, e2 = n x e1.
    const Vec3 e1 = E1.normalized();
    const Vec3 e2 = E1.cross(E2).normalized().cross(e1);
    Mat2 Dm;
    Dm << E1.dot(e1), E2.dot(e1), E1.dot(e2), E2.dot(e2);
    if (!(std::abs(Dm.determinant()) > 0.0)) throw std::invalid_argument("TriangleMembrane: degenerate triangle");
    dm_inv_.push_back(Dm.inverse());
    a0_.push_back(0.5 * std::abs(Dm.determinant()));
  }
}

EdgeMembrane::EdgeMembrane(const SurfaceMesh& ref) {
  std::map<std::pair<int, int>, std::size_t> index;
  for (const Tri& t : ref.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3], opp = t[(e + 2) % 3];
      const auto key = std::minmax(a, b);
      auto it = index.find(key);
      if (it == index.end()) {
        index.emplace(key, edges_.size());
        edges_.push_back({a, b, opp, -1, (ref.vertices[a] - ref.vertices[b]).norm()});
      } else {
        edges_[it->second].d = opp;
      }
    }
}

void EdgeMembrane::add_forces(const MembraneMooneyRivlin& law, const std::vector<Vec3>& x, std::vector<Vec3>& f) const {
  // cot of the angle at vertex o in the triangle (o, p, q)
  auto cot = [&](int o, int p, int q) {
    const Vec3 u = x[p] - x[o], v = x[q] - x[o];
    return u.dot(v) / u.cross(v).norm();
  };
  for (const Edge& e : edges_) {
    const Vec3 d = x[e.b] - x[e.a];
    const double lambda = d.norm() / e.L0;  // (3a) extension ratio of the edge
    double w = 0.5 * cot(e.c, e.a, e.b);    // cotangent width, NUMERICS §3.4 Resolution A
    if (e.d >= 0) w += 0.5 * cot(e.d, e.a, e.b);
    const Vec3 fe = law.equibiaxial_tension(lambda) * w * d;  // (3b)-(3c): T * width * ds * e_k
    f[e.a] += fe;
    f[e.b] -= fe;
  }
}

}  // namespace hibmpm
