#pragma once
// Uniform bins over the triangles of a surface (NUMERICS §2.2): every triangle is listed in
// each bin its bounding box overlaps. Built in O(triangles); rebuilt whenever the surface
// moves or deforms. Queries: triangles near a box, the exact closest surface point within a
// radius, and the crossing parity of an axis-parallel ray.
#include <cstdint>
#include <vector>

#include "ib/surface.hpp"
#include "ib/triangle_geometry.hpp"

namespace hibmpm {

class TriangleBins {
 public:
  TriangleBins() = default;
  /// Bins of edge `cell` (0: the mean longest triangle edge) over the surface's bounding box;
  /// at most ~8 bins per triangle in total (the cell grows otherwise).
  TriangleBins(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double cell = 0.0);
  void build(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double cell = 0.0);

  const Aabb& bounds() const { return bounds_; }
  double cell() const { return cell_; }
  Int3 bins() const { return nb_; }
  /// Mean edge length of the surface (length scale of the tolerances).
  double mean_edge() const { return mean_edge_; }
  const std::vector<Vec3>& vertices() const { return *x_; }
  const std::vector<Tri>& triangles() const { return *tris_; }
  const Aabb& triangle_box(int t) const { return tbox_[t]; }

  /// Calls f(t) once for every triangle listed in a bin that overlaps [lo, hi].
  template <class F>
  void for_each_near(const Vec3& lo, const Vec3& hi, F&& f) const;

  struct Closest {
    int triangle = -1;  // -1: no surface point within the radius
    TrianglePoint at;
  };
  /// The closest surface point to p if it is nearer than `radius` (exact point-triangle distances).
  Closest closest(const Vec3& p, double radius) const;
  /// The closest surface point to p, however far (empty surface: no triangle).
  Closest closest_anywhere(const Vec3& p) const;

  /// Crossings of the ray from p along sign * e_axis with the surface: 0/1 parity, or -1 when
  /// the ray is degenerate (grazes an edge/vertex, or p lies on the surface).
  int ray_parity(const Vec3& p, int axis, int sign) const;

 private:
  Closest closest_within(const Vec3& p, double radius) const;
  Int3 bin_of(const Vec3& p) const;  // clamped to the bin range
  std::ptrdiff_t bin_id(int i, int j, int k) const { return (std::ptrdiff_t(k) * nb_[1] + j) * nb_[0] + i; }

  const std::vector<Vec3>* x_ = nullptr;
  const std::vector<Tri>* tris_ = nullptr;
  Aabb bounds_;
  double cell_ = 1.0, mean_edge_ = 1.0;
  Int3 nb_{1, 1, 1};
  std::vector<Aabb> tbox_;
  std::vector<std::array<Int3, 2>> trange_;  // bin range [lo, hi] (inclusive) of each triangle
  std::vector<std::int32_t> start_, items_;  // CSR: triangles of bin b are items_[start_[b] .. start_[b+1])
};

template <class F>
void TriangleBins::for_each_near(const Vec3& lo, const Vec3& hi, F&& f) const {
  if (tris_ == nullptr || (hi.array() < bounds_.lo.array()).any() || (lo.array() > bounds_.hi.array()).any()) return;
  const Int3 a = bin_of(lo), b = bin_of(hi);
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const std::ptrdiff_t id = bin_id(i, j, k);
        for (std::int32_t n = start_[id]; n < start_[id + 1]; ++n) {
          const int t = items_[n];
          // Visit a triangle only in the first bin of its range inside the query range.
          const auto& r = trange_[t];
          if (i != std::max(r[0][0], a[0]) || j != std::max(r[0][1], a[1]) || k != std::max(r[0][2], a[2])) continue;
          f(t);
        }
      }
}

}  // namespace hibmpm
