#include "solid/material_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace hibmpm {

void MaterialPoints::add(const Vec3& pos, double mass, double volume) {
  x.push_back(pos);
  v.push_back(Vec3::Zero());
  m.push_back(mass);
  V0.push_back(volume);
  F.push_back(Mat3::Identity());
  sigma.push_back(Mat3::Zero());
  E.push_back(Mat3::Zero());
  B.push_back(Mat3::Zero());
  f_ext.push_back(Vec3::Zero());
  fixed.push_back(0);
}

double total_mass(const MaterialPoints& p) {
  double s = 0.0;
  for (double mi : p.m) s += mi;
  return s;
}

Vec3 linear_momentum(const MaterialPoints& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p.m[i] * p.v[i];
  return s;
}

Vec3 angular_momentum(const MaterialPoints& p, const Vec3& about) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p.m[i] * (p.x[i] - about).cross(p.v[i]);
  return s;
}

double kinetic_energy(const MaterialPoints& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += 0.5 * p.m[i] * p.v[i].squaredNorm();
  return s;
}

namespace {
// Inside test by the parity of the crossings of a vertical ray, one cached column per (x, y).
// The column is shifted by a tiny irrational offset so that it never hits an edge exactly.
class ColumnInside {
 public:
  ColumnInside(const SurfaceMesh& s, double scale) : s_(s), eps_(1e-9 * scale) {}
  bool operator()(long key, double x, double y, double z) {
    auto it = cache_.find(key);
    if (it == cache_.end()) it = cache_.emplace(key, crossings(x + eps_ * std::numbers::sqrt2, y + eps_ * std::numbers::sqrt3)).first;
    const std::vector<double>& c = it->second;
    return (std::lower_bound(c.begin(), c.end(), z) - c.begin()) % 2 == 1;
  }

 private:
  std::vector<double> crossings(double x, double y) const {
    std::vector<double> z;
    for (const Tri& t : s_.triangles) {
      const Vec3 &a = s_.vertices[t[0]], &b = s_.vertices[t[1]], &c = s_.vertices[t[2]];
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (area == 0.0) continue;  // vertical triangle
      const double l0 = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
      const double l1 = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
      const double l2 = 1.0 - l0 - l1;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      z.push_back(l0 * a.z() + l1 * b.z() + l2 * c.z());
    }
    std::sort(z.begin(), z.end());
    return z;
  }
  const SurfaceMesh& s_;
  double eps_;
  std::unordered_map<long, std::vector<double>> cache_;
};
}  // namespace

MaterialPoints fill_volume(const SurfaceMesh& surf, double d, double rho0, const Vec3& org, int ns) {
  Vec3 lo = surf.vertices.at(0), hi = lo;
  for (const Vec3& p : surf.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  int i0[3], n[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = int(std::floor((lo[a] - org[a]) / d)) - 1;
    n[a] = int(std::floor((hi[a] - org[a]) / d)) + 2 - i0[a];
  }
  auto cell = [&](int i, int j, int k) { return i + n[0] * (j + n[1] * k); };
  auto centre = [&](int i, int j, int k) { return Vec3(org + d * Vec3(i0[0] + i + 0.5, i0[1] + j + 0.5, i0[2] + k + 0.5)); };
  const int N = n[0] * n[1] * n[2];
  ColumnInside inside(surf, (hi - lo).norm());
  // Centre flags (column keys 0 .. n0 n1 - 1).
  std::vector<char> in_c(N);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Vec3 c = centre(i, j, k);
        in_c[cell(i, j, k)] = inside(i + long(n[0]) * j, c.x(), c.y(), c.z());
      }
  // Cut cells: those overlapped by a triangle's bounding box.
  std::vector<char> cut(N, 0);
  for (const Tri& t : surf.triangles) {
    Vec3 a = surf.vertices[t[0]], b = a;
    for (int v : t) a = a.cwiseMin(surf.vertices[v]), b = b.cwiseMax(surf.vertices[v]);
    int l[3], u[3];
    for (int q = 0; q < 3; ++q) {
      l[q] = std::max(0, int(std::floor((a[q] - org[q]) / d - 1e-9)) - i0[q]);
      u[q] = std::min(n[q] - 1, int(std::floor((b[q] - org[q]) / d + 1e-9)) - i0[q]);
    }
    for (int k = l[2]; k <= u[2]; ++k)
      for (int j = l[1]; j <= u[1]; ++j)
        for (int i = l[0]; i <= u[0]; ++i) cut[cell(i, j, k)] = 1;
  }
  std::vector<double> vol(N, 0.0);
  const double dv = d * d * d / (double(ns) * ns * ns);
  const long sub_key0 = long(n[0]) * n[1];  // sub-sample column keys follow the centre keys
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const char ic = in_c[cell(i, j, k)];
        if (!cut[cell(i, j, k)]) {  // whole cube inside or outside
          if (ic) vol[cell(i, j, k)] += d * d * d;
          continue;
        }
        for (int c = 0; c < ns; ++c)
          for (int b = 0; b < ns; ++b)
            for (int a = 0; a < ns; ++a) {
              const Vec3 q = centre(i, j, k) + d * Vec3((a + 0.5) / ns - 0.5, (b + 0.5) / ns - 0.5, (c + 0.5) / ns - 0.5);
              const long key = sub_key0 + (long(i) * ns + a) + long(n[0]) * ns * (long(j) * ns + b);
              if (!inside(key, q.x(), q.y(), q.z())) continue;
              if (ic) {
                vol[cell(i, j, k)] += dv;
                continue;
              }
              // An inside sample of a cell whose centre is outside: nearest inside point.
              int best = -1;
              double bd = std::numeric_limits<double>::max();
              for (int dk = -1; dk <= 1; ++dk)
                for (int dj = -1; dj <= 1; ++dj)
                  for (int di = -1; di <= 1; ++di) {
                    const int ii = i + di, jj = j + dj, kk = k + dk;
                    if (ii < 0 || jj < 0 || kk < 0 || ii >= n[0] || jj >= n[1] || kk >= n[2]) continue;
                    if (!in_c[cell(ii, jj, kk)]) continue;
                    const double dist = (centre(ii, jj, kk) - q).squaredNorm();
                    if (dist < bd) bd = dist, best = cell(ii, jj, kk);
                  }
              if (best >= 0) vol[best] += dv;
            }
      }
  MaterialPoints pts;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (in_c[cell(i, j, k)] && vol[cell(i, j, k)] > 0.0) pts.add(centre(i, j, k), rho0 * vol[cell(i, j, k)], vol[cell(i, j, k)]);
  return pts;
}

std::size_t add_surface_points(MaterialPoints& p, const SurfaceMesh& surface, double depth) {
  const std::size_t first = p.size(), interior = p.size();
  const std::vector<double> area = vertex_areas(surface.vertices, surface.triangles);
  for (std::size_t v = 0; v < surface.vertices.size(); ++v) {
    const Vec3& x = surface.vertices[v];
    std::size_t near = interior;
    double best = std::numeric_limits<double>::max();
    for (std::size_t s = 0; s < interior; ++s) {  // brute force: runs once per body
      const double d = (p.x[s] - x).squaredNorm();
      if (d < best) best = d, near = s;
    }
    double V = 0.0, m = 0.0;
    if (near < interior) {
      V = std::min(depth * area[v], 0.5 * p.V0[near]);
      m = p.m[near] * V / p.V0[near];
      p.V0[near] -= V;
      p.m[near] -= m;
    }
    p.add(x, m, V);
  }
  return first;
}

}  // namespace hibmpm
