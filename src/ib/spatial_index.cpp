#include "ib/spatial_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hibmpm {

TriangleBins::TriangleBins(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double cell) {
  build(x, tris, cell);
}

void TriangleBins::build(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double cell) {
  if (tris.empty()) throw std::invalid_argument("TriangleBins: empty surface");
  x_ = &x;
  tris_ = &tris;
  const std::size_t m = tris.size();
  tbox_.assign(m, Aabb{});
  bounds_ = Aabb{};
  double longest = 0.0, edges = 0.0;
  for (std::size_t t = 0; t < m; ++t) {
    const Vec3 &a = x[tris[t][0]], &b = x[tris[t][1]], &c = x[tris[t][2]];
    tbox_[t].add(a);
    tbox_[t].add(b);
    tbox_[t].add(c);
    bounds_.add(a);
    bounds_.add(b);
    bounds_.add(c);
    const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
    longest += std::max({ab, bc, ca});
    edges += ab + bc + ca;
  }
  mean_edge_ = edges / (3.0 * double(m));
  const Vec3 ext = (bounds_.hi - bounds_.lo).cwiseMax(Vec3::Constant(1e-12 * (bounds_.hi - bounds_.lo).norm()));
  cell_ = cell > 0 ? cell : longest / double(m);
  // Keep the bin count below ~8 per triangle (and 2^24 in all).
  const double max_bins = std::min(8.0 * double(m) + 64.0, 16777216.0);
  while ((ext / cell_).array().ceil().prod() > max_bins) cell_ *= 1.25;
  for (int d = 0; d < 3; ++d) nb_[d] = std::max(1, int(std::ceil(ext[d] / cell_)));
  const std::size_t nbins = std::size_t(nb_[0]) * nb_[1] * nb_[2];
  trange_.resize(m);
  start_.assign(nbins + 1, 0);
  for (std::size_t t = 0; t < m; ++t) {
    trange_[t] = {bin_of(tbox_[t].lo), bin_of(tbox_[t].hi)};
    const auto& r = trange_[t];
    for (int k = r[0][2]; k <= r[1][2]; ++k)
      for (int j = r[0][1]; j <= r[1][1]; ++j)
        for (int i = r[0][0]; i <= r[1][0]; ++i) ++start_[bin_id(i, j, k) + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b) start_[b + 1] += start_[b];
  items_.resize(std::size_t(start_[nbins]));
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t t = 0; t < m; ++t) {
    const auto& r = trange_[t];
    for (int k = r[0][2]; k <= r[1][2]; ++k)
      for (int j = r[0][1]; j <= r[1][1]; ++j)
        for (int i = r[0][0]; i <= r[1][0]; ++i) items_[fill[bin_id(i, j, k)]++] = std::int32_t(t);
  }
}

Int3 TriangleBins::bin_of(const Vec3& p) const {
  Int3 b;
  for (int d = 0; d < 3; ++d) b[d] = std::clamp(int(std::floor((p[d] - bounds_.lo[d]) / cell_)), 0, nb_[d] - 1);
  return b;
}

TriangleBins::Closest TriangleBins::closest(const Vec3& p, double radius) const {
  // Most queries find a point within a bin: search the bins within half a cell first; a point
  // found nearer than that is the answer (every nearer triangle's box meets that small cube).
  const double r1 = 0.5 * cell_;
  if (r1 < radius) {
    const Closest c = closest_within(p, r1);
    if (c.triangle >= 0) return c;
  }
  return closest_within(p, radius);
}

TriangleBins::Closest TriangleBins::closest_anywhere(const Vec3& p) const {
  // Every triangle lies within the bounds' diagonal of their nearest point to p.
  const double reach = (bounds_.hi - bounds_.lo).norm() + (p - p.cwiseMax(bounds_.lo).cwiseMin(bounds_.hi)).norm();
  return closest(p, 2.0 * reach + 1e-300);
}

TriangleBins::Closest TriangleBins::closest_within(const Vec3& p, double radius) const {
  Closest best;
  double best2 = radius * radius;
  const std::vector<Vec3>& x = *x_;
  const std::vector<Tri>& tris = *tris_;
  for_each_near(p - Vec3::Constant(radius), p + Vec3::Constant(radius), [&](int t) {
    // Lower bound of the distance from the triangle's box: skip triangles that cannot win.
    const Aabb& b = tbox_[t];
    const Vec3 gap = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(Vec3::Zero());
    if (gap.squaredNorm() >= best2) return;
    const TrianglePoint q = closest_point_on_triangle(p, x[tris[t][0]], x[tris[t][1]], x[tris[t][2]]);
    // Ties (a closest point on a shared edge or vertex) go to the lower triangle index, so
    // the result does not depend on the visiting order.
    if (q.distance2 < best2 || (q.distance2 == best2 && best.triangle >= 0 && t < best.triangle)) {
      best2 = q.distance2;
      best.triangle = t;
      best.at = q;
    }
  });
  return best;
}

int TriangleBins::ray_parity(const Vec3& p, int axis, int sign) const {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  // A ray outside the bounds' cross-section, or starting beyond them, meets nothing.
  const double on_surface = 1e-10 * mean_edge_;
  if (p[u] < bounds_.lo[u] - on_surface || p[u] > bounds_.hi[u] + on_surface || p[v] < bounds_.lo[v] - on_surface ||
      p[v] > bounds_.hi[v] + on_surface)
    return 0;
  if ((sign > 0 && p[axis] > bounds_.hi[axis] + on_surface) || (sign < 0 && p[axis] < bounds_.lo[axis] - on_surface))
    return 0;
  const std::vector<Vec3>& x = *x_;
  const std::vector<Tri>& tris = *tris_;
  const Int3 b0 = bin_of(p);
  Int3 lo = b0, hi = b0;
  if (sign > 0)
    hi[axis] = nb_[axis] - 1;
  else
    lo[axis] = 0;
  // Points on a bin face may belong to either bin: take the neighbouring column too.
  for (int d : {u, v}) {
    const double s = (p[d] - bounds_.lo[d]) / cell_;
    if (std::abs(s - std::round(s)) < 1e-9) {
      lo[d] = std::max(0, int(std::round(s)) - 1);
      hi[d] = std::min(nb_[d] - 1, int(std::round(s)));
    }
  }
  int crossings = 0;
  bool degenerate = false;
  for (int k = lo[2]; k <= hi[2] && !degenerate; ++k)
    for (int j = lo[1]; j <= hi[1] && !degenerate; ++j)
      for (int i = lo[0]; i <= hi[0] && !degenerate; ++i) {
        const std::ptrdiff_t id = bin_id(i, j, k);
        for (std::int32_t n = start_[id]; n < start_[id + 1]; ++n) {
          const int t = items_[n];
          const auto& r = trange_[t];
          if (i != std::max(r[0][0], lo[0]) || j != std::max(r[0][1], lo[1]) || k != std::max(r[0][2], lo[2]))
            continue;  // visited in an earlier bin of this column
          const Aabb& tb = tbox_[t];
          if (p[u] < tb.lo[u] - on_surface || p[u] > tb.hi[u] + on_surface || p[v] < tb.lo[v] - on_surface ||
              p[v] > tb.hi[v] + on_surface)
            continue;
          const RayHit h = axis_ray_triangle(p, axis, sign, x[tris[t][0]], x[tris[t][1]], x[tris[t][2]], on_surface);
          if (h == RayHit::degenerate) {
            degenerate = true;
            break;
          }
          if (h == RayHit::hit) ++crossings;
        }
      }
  return degenerate ? -1 : crossings % 2;
}

}  // namespace hibmpm
