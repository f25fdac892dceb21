#include "solid/surface.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace hibmpm {

namespace {
// Merges vertices that coincide (to 1e-9 of the size) while building a mesh.
class VertexMerger {
 public:
  explicit VertexMerger(double scale) : q_(1e-9 * scale) {}
  int add(const Vec3& p, std::vector<Vec3>& out) {
    const auto key = std::make_tuple(std::llround(p.x() / q_), std::llround(p.y() / q_), std::llround(p.z() / q_));
    auto it = map_.find(key);
    if (it != map_.end()) return it->second;
    out.push_back(p);
    map_.emplace(key, int(out.size()) - 1);
    return int(out.size()) - 1;
  }

 private:
  double q_;
  std::map<std::tuple<long long, long long, long long>, int> map_;
};

// Splits the triangle (a, b, c) into n^2 triangles through the map `place` applied to the
// planar sub-triangle points (the vertices are merged by position).
template <class Place>
void subdivide(const Vec3& a, const Vec3& b, const Vec3& c, int n, Place&& place, VertexMerger& merge,
               SurfaceMesh& m) {
  auto vid = [&](int i, int j) {  // point a + i/n (b-a) + j/n (c-a)
    const Vec3 p = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
    return merge.add(place(p), m.vertices);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      m.triangles.push_back({vid(i, j), vid(i + 1, j), vid(i, j + 1)});
      if (i + j + 1 < n) m.triangles.push_back({vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
    }
}
}  // namespace

SurfaceMesh icosphere(int frequency, double radius, const Vec3& centre) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Vec3, 12> v = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                                  Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                                  Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  SurfaceMesh m;
  VertexMerger merge(radius);
  auto place = [&](const Vec3& p) { return Vec3(centre + radius * p.normalized()); };
  for (const auto& tri : f) subdivide(v[tri[0]], v[tri[1]], v[tri[2]], frequency, place, merge, m);
  return m;
}

SurfaceMesh box_surface(const Vec3& lo, const Vec3& hi, int n) {
  SurfaceMesh m;
  VertexMerger merge((hi - lo).norm());
  auto id = [](const Vec3& p) { return p; };
  auto corner = [&](int a, int b, int c) { return Vec3(a ? hi.x() : lo.x(), b ? hi.y() : lo.y(), c ? hi.z() : lo.z()); };
  // Each face as two triangles (p00, p10, p11) and (p00, p11, p01), counter-clockwise from outside.
  auto face = [&](const Vec3& p00, const Vec3& p10, const Vec3& p11, const Vec3& p01) {
    subdivide(p00, p10, p01, n, id, merge, m);  // lower-left half of the quad
    // Upper-right half: the triangle (p11, p01, p10) subdivided the same way.
    subdivide(p11, p01, p10, n, id, merge, m);
  };
  face(corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0));  // z = lo
  face(corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1));  // z = hi
  face(corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1));  // y = lo
  face(corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0));  // y = hi
  face(corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0));  // x = lo
  face(corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1));  // x = hi
  return m;
}

double surface_area(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  double a = 0.0;
  for (const Tri& t : tris) a += 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
  return a;
}

double enclosed_volume(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  double v = 0.0;
  for (const Tri& t : tris) v += x[t[0]].dot(x[t[1]].cross(x[t[2]])) / 6.0;
  return v;
}

double winding_number(const std::vector<Vec3>& x, const std::vector<Tri>& tris, const Vec3& p) {
  // Van Oosterom & Strackee solid angle of each triangle seen from p.
  double w = 0.0;
  for (const Tri& t : tris) {
    const Vec3 a = x[t[0]] - p, b = x[t[1]] - p, c = x[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    w += 2.0 * std::atan2(num, den);
  }
  return w / (4.0 * std::numbers::pi);
}

std::vector<double> vertex_areas(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  std::vector<double> a(x.size(), 0.0);
  for (const Tri& t : tris) {
    const double at = 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
    for (int v : t) a[v] += at / 3.0;
  }
  return a;
}

void add_pressure_forces(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double p, std::vector<Vec3>& f) {
  for (const Tri& t : tris) {
    const Vec3 load = (p / 6.0) * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);  // p * area vector / 3
    for (int v : t) f[v] += load;
  }
}

}  // namespace hibmpm
