#include "ib/surface.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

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
void subdivide(const Vec3& a, const Vec3& b, const Vec3& c, int n, Place&& place, VertexMerger& merge, SurfaceMesh& m) {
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

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

void flip_all(SurfaceMesh& m) {
  for (Tri& t : m.triangles) std::swap(t[1], t[2]);
}
}  // namespace

SurfaceMesh icosphere(int frequency, double radius, const Vec3& centre) {
  require(frequency >= 1 && radius > 0, "icosphere: frequency >= 1 and radius > 0 required");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::array<Vec3, 12> v = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                                  Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                                  Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  const int f[20][3] = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  SurfaceMesh m;
  VertexMerger merge(radius);
  auto place = [&](const Vec3& p) { return Vec3(centre + radius * p.normalized()); };
  for (const auto& tri : f) subdivide(v[tri[0]], v[tri[1]], v[tri[2]], frequency, place, merge, m);
  return m;
}

SurfaceMesh sphere_surface(int triangles, double radius, const Vec3& centre) {
  require(triangles >= 20, "sphere_surface: at least 20 triangles");
  const int f = std::max(1, int(std::lround(std::sqrt(triangles / 20.0))));
  return icosphere(f, radius, centre);
}

SurfaceMesh ellipsoid_surface(int frequency, const Vec3& axes, const Vec3& centre) {
  require((axes.array() > 0).all(), "ellipsoid_surface: positive semi-axes required");
  SurfaceMesh m = icosphere(frequency, 1.0);
  for (Vec3& x : m.vertices) x = centre + axes.cwiseProduct(x);
  return m;
}

SurfaceMesh box_surface(const Vec3& lo, const Vec3& hi, int n) {
  require((hi.array() > lo.array()).all() && n >= 1, "box_surface: hi > lo and n >= 1 required");
  SurfaceMesh m;
  VertexMerger merge((hi - lo).norm());
  auto id = [](const Vec3& p) { return p; };
  auto corner = [&](int a, int b, int c) {
    return Vec3(a ? hi.x() : lo.x(), b ? hi.y() : lo.y(), c ? hi.z() : lo.z());
  };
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

SurfaceMesh cylinder_surface(double radius, double z_lo, double z_hi, int segments, int layers, int rings,
                             const Vec3& centre) {
  require(radius > 0 && z_hi > z_lo && segments >= 3 && layers >= 1 && rings >= 1,
          "cylinder_surface: radius > 0, z_hi > z_lo, segments >= 3, layers >= 1, rings >= 1 required");
  SurfaceMesh m;
  const int ns = segments;
  auto ring_point = [&](double rr, int i, double z) {
    const double a = 2.0 * std::numbers::pi * i / ns;
    return Vec3(centre + Vec3(rr * std::cos(a), rr * std::sin(a), z));
  };
  // Side: (layers + 1) rings of ns vertices; the outermost cap rings are these rings.
  auto side = [&](int j, int i) { return j * ns + (i % ns); };
  for (int j = 0; j <= layers; ++j)
    for (int i = 0; i < ns; ++i) m.vertices.push_back(ring_point(radius, i, z_lo + (z_hi - z_lo) * j / layers));
  for (int j = 0; j < layers; ++j)
    for (int i = 0; i < ns; ++i) {
      m.triangles.push_back({side(j, i), side(j, i + 1), side(j + 1, i + 1)});
      m.triangles.push_back({side(j, i), side(j + 1, i + 1), side(j + 1, i)});
    }
  // Caps: centre vertex, inner rings k = 1..rings-1, outer ring = the side's end ring.
  auto cap = [&](double z, int outer_ring, bool top) {
    const int c = int(m.vertices.size());
    m.vertices.push_back(centre + Vec3(0, 0, z));
    const int first = int(m.vertices.size());
    for (int k = 1; k < rings; ++k)
      for (int i = 0; i < ns; ++i) m.vertices.push_back(ring_point(radius * k / rings, i, z));
    auto v = [&](int k, int i) { return k == rings ? side(outer_ring, i) : first + (k - 1) * ns + (i % ns); };
    auto add = [&](int a, int b, int d) { m.triangles.push_back(top ? Tri{a, b, d} : Tri{a, d, b}); };
    for (int i = 0; i < ns; ++i) add(c, v(1, i), v(1, i + 1));
    for (int k = 1; k < rings; ++k)
      for (int i = 0; i < ns; ++i) {
        add(v(k, i), v(k + 1, i), v(k + 1, i + 1));
        add(v(k, i), v(k + 1, i + 1), v(k, i + 1));
      }
  };
  cap(z_hi, layers, true);
  cap(z_lo, 0, false);
  return m;
}

SurfaceMesh tube_surface(double r_inner, double r_outer, double z_lo, double z_hi, int segments, int layers,
                         const Vec3& centre) {
  require(r_inner > 0 && r_outer > r_inner && z_hi > z_lo && segments >= 3 && layers >= 1,
          "tube_surface: 0 < r_inner < r_outer, z_hi > z_lo, segments >= 3, layers >= 1 required");
  SurfaceMesh m;
  const int ns = segments;
  // wall w = 0 (outer), 1 (inner): (layers + 1) rings of ns vertices each
  auto id = [&](int w, int j, int i) { return (w * (layers + 1) + j) * ns + (i % ns); };
  for (int w = 0; w < 2; ++w)
    for (int j = 0; j <= layers; ++j)
      for (int i = 0; i < ns; ++i) {
        const double a = 2.0 * std::numbers::pi * i / ns, rr = w == 0 ? r_outer : r_inner;
        m.vertices.push_back(centre + Vec3(rr * std::cos(a), rr * std::sin(a), z_lo + (z_hi - z_lo) * j / layers));
      }
  for (int j = 0; j < layers; ++j)
    for (int i = 0; i < ns; ++i) {
      // outer wall faces away from the axis, inner wall towards it
      m.triangles.push_back({id(0, j, i), id(0, j, i + 1), id(0, j + 1, i + 1)});
      m.triangles.push_back({id(0, j, i), id(0, j + 1, i + 1), id(0, j + 1, i)});
      m.triangles.push_back({id(1, j, i), id(1, j + 1, i + 1), id(1, j, i + 1)});
      m.triangles.push_back({id(1, j, i), id(1, j + 1, i), id(1, j + 1, i + 1)});
    }
  for (int i = 0; i < ns; ++i) {
    // annular caps: bottom faces -z, top +z
    m.triangles.push_back({id(0, 0, i), id(1, 0, i), id(1, 0, i + 1)});
    m.triangles.push_back({id(0, 0, i), id(1, 0, i + 1), id(0, 0, i + 1)});
    m.triangles.push_back({id(0, layers, i), id(1, layers, i + 1), id(1, layers, i)});
    m.triangles.push_back({id(0, layers, i), id(0, layers, i + 1), id(1, layers, i + 1)});
  }
  return m;
}

SurfaceMesh torus_surface(double R, double r, int n_major, int n_minor, const Vec3& centre) {
  require(R > r && r > 0 && n_major >= 3 && n_minor >= 3, "torus_surface: R > r > 0, n_major, n_minor >= 3 required");
  SurfaceMesh m;
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      const double u = 2.0 * std::numbers::pi * i / n_major, v = 2.0 * std::numbers::pi * j / n_minor;
      m.vertices.push_back(
          centre + Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
    }
  auto id = [&](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

void scale(SurfaceMesh& m, const Vec3& s) {
  require((s.array() != 0).all(), "scale: zero scale factor");
  for (Vec3& x : m.vertices) x = s.cwiseProduct(x);
  if (s.prod() < 0) flip_all(m);
}

void rotate(SurfaceMesh& m, const Eigen::Matrix3d& R) {
  for (Vec3& x : m.vertices) x = R * x;
  if (R.determinant() < 0) flip_all(m);
}

void translate(SurfaceMesh& m, const Vec3& d) {
  for (Vec3& x : m.vertices) x += d;
}

Eigen::Matrix3d rotation(const Vec3& axis, double angle) {
  require(axis.norm() > 0, "rotation: zero axis");
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Vec3 triangle_normal(const std::vector<Vec3>& x, const Tri& t) {
  const Vec3 n = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
  const double l = n.norm();
  return l > 0 ? Vec3(n / l) : Vec3::Zero();
}

double triangle_area(const std::vector<Vec3>& x, const Tri& t) {
  return 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
}

double surface_area(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  double a = 0.0;
  for (const Tri& t : tris) a += triangle_area(x, t);
  return a;
}

std::vector<double> triangle_mean_curvature(const SurfaceMesh& m, double feature_angle) {
  const std::size_t nt = m.triangles.size();
  std::vector<Vec3> area_normal(nt);
  std::vector<std::vector<int>> at_vertex(m.vertices.size());
  for (std::size_t f = 0; f < nt; ++f) {
    const Tri& t = m.triangles[f];
    area_normal[f] = 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    for (int v : t) at_vertex[v].push_back(static_cast<int>(f));
  }
  const double cos_feature = std::cos(feature_angle);
  std::vector<double> curvature(nt, 0.0);
  for (std::size_t f = 0; f < nt; ++f) {
    const Tri& t = m.triangles[f];
    const double area = area_normal[f].norm();
    if (area == 0.0) continue;
    const Vec3 n = area_normal[f] / area;
    double divergence = 0.0;
    for (int i = 0; i < 3; ++i) {
      Vec3 corner = Vec3::Zero();
      for (int g : at_vertex[t[i]])
        if (area_normal[g].dot(n) >= cos_feature * area_normal[g].norm()) corner += area_normal[g];
      // grad lambda_i = n x (opposite edge, counter-clockwise) / (2 A)
      const Vec3 grad = n.cross(m.vertices[t[(i + 2) % 3]] - m.vertices[t[(i + 1) % 3]]) / (2.0 * area);
      divergence += corner.normalized().dot(grad);
    }
    curvature[f] = 0.5 * divergence;
  }
  return curvature;
}

double enclosed_volume(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  double v = 0.0;
  for (const Tri& t : tris) v += x[t[0]].dot(x[t[1]].cross(x[t[2]])) / 6.0;
  return v;
}

// Each triangle spans a tetrahedron with the origin, of signed volume v and centroid (a + b + c) / 4.
Vec3 volume_moment(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  Vec3 m = Vec3::Zero();
  for (const Tri& t : tris) m += x[t[0]].dot(x[t[1]].cross(x[t[2]])) / 6.0 * (x[t[0]] + x[t[1]] + x[t[2]]) / 4.0;
  return m;
}

double mean_vertex_radius(const std::vector<Vec3>& x) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : x) c += p;
  c /= double(x.size());
  double r = 0.0;
  for (const Vec3& p : x) r += (p - c).norm();
  return r / double(x.size());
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

Aabb bounding_box(const std::vector<Vec3>& x) {
  Aabb b;
  for (const Vec3& p : x) b.add(p);
  return b;
}

}  // namespace hibmpm
