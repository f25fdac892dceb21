#include "ib/classification.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace hibmpm {

// Robustness argument (docs/immersed-boundary.md):
// * A node is "near" if its exact distance to the surface is below ds0 (Eq. 24 with the exact
//   point-triangle distance instead of the centroid distance, NUMERICS §2.2).
// * Near nodes: the side follows from the closest surface point x_G. If every triangle
//   touching x_G (one for a face point, two for an edge, the fan for a vertex) sees the node
//   on the same side with a clear margin, that is the side (it implies the sign of the
//   angle-weighted pseudo-normal, exact for closed manifold meshes: Baerentzen & Aanaes 2005);
//   this is the paper's normal-sign test applied to the triangles at the closest point. At
//   sharp or thin features where they disagree, the crossing parity of axis rays decides
//   (rays that graze an edge or vertex are discarded; two agreeing rays win); if every ray
//   is degenerate, the generalised winding number.
// * Far nodes (distance >= ds0 >= h): two index neighbours p, q at |p-q| <= h that are on
//   different sides have a surface point on the segment, so min(d_p, d_q) <= h/2 < ds0 and one
//   of them is near. Hence index-connected far nodes inside a block share a side: one ray vote
//   per connected group. Blocks that no triangle box comes within ds0 of are entirely far.

std::string ClassificationStats::summary() const {
  return fmt::format(
      "near {} (sign test {}, ray vote {}, winding {}, on surface {}), far groups {}, blocks {} (outside {}, "
      "uniform {}, scanned {}), IB nodes {}, solid nodes {}, fresh {} (forced IB {}), dead {}",
      near_nodes, sign_test, ray_vote, winding, on_surface, far_components, blocks, blocks_outside, blocks_uniform,
      blocks_scanned, ib_nodes, solid_nodes, fresh_nodes, fresh_forced, dead_nodes);
}

IbClassifier::IbClassifier(const Grid& grid, int block)
    : grid_(grid), inside_(grid.local_size(), 0), near_id_(grid.local_size(), -1), halo_(grid, "ib_inside") {
  const Box& g = grid.owned();
  for (int bk = g.lo[2]; bk < g.hi[2]; bk += block)
    for (int bj = g.lo[1]; bj < g.hi[1]; bj += block)
      for (int bi = g.lo[0]; bi < g.hi[0]; bi += block) {
        Block b;
        b.box = {{bi, bj, bk},
                 {std::min(bi + block, g.hi[0]), std::min(bj + block, g.hi[1]), std::min(bk + block, g.hi[2])}};
        double h2 = 0.0;
        for_each(b.box, [&](int i, int j, int k) {
          const Vec3 p = grid.x(i, j, k);
          b.aabb.add(p);
          if (i + 1 < b.box.hi[0]) h2 = std::max(h2, (grid.x(i + 1, j, k) - p).squaredNorm());
          if (j + 1 < b.box.hi[1]) h2 = std::max(h2, (grid.x(i, j + 1, k) - p).squaredNorm());
          if (k + 1 < b.box.hi[2]) h2 = std::max(h2, (grid.x(i, j, k + 1) - p).squaredNorm());
        });
        b.h = std::sqrt(h2);
        blocks_.push_back(b);
      }
}

void IbClassifier::merge_bodies(const std::vector<SurfaceMesh>& bodies) {
  x_.clear();
  tris_.clear();
  body_of_.clear();
  first_tri_.clear();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const int off = int(x_.size());
    first_tri_.push_back(int(tris_.size()));
    x_.insert(x_.end(), bodies[b].vertices.begin(), bodies[b].vertices.end());
    for (const Tri& t : bodies[b].triangles) {
      tris_.push_back({t[0] + off, t[1] + off, t[2] + off});
      body_of_.push_back(int(b));
    }
  }
  const std::size_t m = tris_.size();
  normal_.resize(m);
  centroid_.resize(m);
  vt_start_.assign(x_.size() + 1, 0);
  for (std::size_t t = 0; t < m; ++t) {
    normal_[t] = triangle_normal(x_, tris_[t]);
    centroid_[t] = (x_[tris_[t][0]] + x_[tris_[t][1]] + x_[tris_[t][2]]) / 3.0;
    for (int v : tris_[t]) ++vt_start_[v + 1];
  }
  for (std::size_t v = 0; v < x_.size(); ++v) vt_start_[v + 1] += vt_start_[v];
  vt_items_.resize(std::size_t(vt_start_.back()));
  std::vector<int> fill(vt_start_.begin(), vt_start_.end() - 1);
  for (std::size_t t = 0; t < m; ++t)
    for (int v : tris_[t]) vt_items_[fill[v]++] = int(t);
}

bool IbClassifier::ray_vote(const Vec3& p, Method& how) const {
  how = Method::ray;
  int in = 0, out = 0;
  // Shortest way out of the surface's bounds first (fewest triangles to test).
  const Aabb& b = bins_.bounds();
  std::array<std::pair<double, int>, 6> dirs;
  for (int d = 0; d < 3; ++d) {
    dirs[2 * d] = {b.hi[d] - p[d], 2 * d};
    dirs[2 * d + 1] = {p[d] - b.lo[d], 2 * d + 1};
  }
  std::sort(dirs.begin(), dirs.end());
  for (const auto& [len, code] : dirs) {
    const int r = bins_.ray_parity(p, code / 2, code % 2 == 0 ? 1 : -1);
    if (r < 0) continue;
    (r ? in : out) += 1;
    if (in == 2 || out == 2) break;
  }
  if (in != out) return in > out;
  how = Method::winding;  // every ray degenerate, or a 1:1 tie
  return std::abs(winding_number(x_, tris_, p)) > 0.5;
}

bool IbClassifier::near_side(const Vec3& p, const Near& c, Method& how) const {
  const double d = std::sqrt(c.at.distance2);
  if (d <= on_surface_) {
    how = Method::on_surface;
    return false;
  }
  if (d > 1e-6 * bins_.mean_edge()) {
    const Vec3 dir = (p - c.at.point) / d;
    const Tri& tri = tris_[c.triangle];
    int sign = 0;
    bool clear = true;
    auto test = [&](int t) {
      const double s = normal_[t].dot(dir);
      if (std::abs(s) < 1e-3) {
        clear = false;
        return;
      }
      const int sg = s > 0 ? 1 : -1;
      if (sign == 0) sign = sg;
      if (sg != sign) clear = false;
    };
    if (c.at.feature == TriFeature::face) {
      test(c.triangle);
    } else if (c.at.feature == TriFeature::edge) {
      const int a = tri[(c.at.local + 1) % 3], e = tri[(c.at.local + 2) % 3];
      for (int n = vt_start_[a]; n < vt_start_[a + 1]; ++n) {
        const Tri& u = tris_[vt_items_[n]];
        if (u[0] == e || u[1] == e || u[2] == e) test(vt_items_[n]);
      }
    } else {
      const int v = tri[c.at.local];
      for (int n = vt_start_[v]; n < vt_start_[v + 1]; ++n) test(vt_items_[n]);
    }
    if (clear && sign != 0) {
      how = Method::sign;
      return sign < 0;
    }
  }
  return ray_vote(p, how);
}

int IbClassifier::paper_rule(const Vec3& p, double ds0) const {
  bool any = false, front = false;
  bins_.for_each_near(p - Vec3::Constant(ds0), p + Vec3::Constant(ds0), [&](int t) {
    if ((centroid_[t] - p).squaredNorm() >= ds0 * ds0) return;
    any = true;
    if (normal_[t].dot(p - centroid_[t]) > 0) front = true;
  });
  if (!any) return -1;
  return front ? 0 : 1;
}

std::uint8_t IbClassifier::inside_label(const Vec3& p, int near, bool two_sided) const {
  if (!two_sided) return 1;
  if (near < 0) {
    // A far node: its container's surface is the nearest one (the bodies neither overlap nor nest).
    near = bins_.closest_anywhere(p).triangle;
  }
  return static_cast<std::uint8_t>(1 + body_of_[near]);
}

IbNode IbClassifier::make_ib_node(const Int3& ijk, const Vec3& p, const Near& c, bool inside) const {
  IbNode n;
  n.ijk = ijk;
  n.body = body_of_[c.triangle];
  n.triangle = c.triangle - first_tri_[n.body];
  n.point = c.at.point;
  n.weights = c.at.weights;
  n.distance = std::sqrt(c.at.distance2);
  n.projection = c.at.feature == TriFeature::face;
  if (n.projection || n.distance <= on_surface_)
    n.normal = inside ? Vec3(-normal_[c.triangle]) : normal_[c.triangle];
  else
    n.normal = (p - c.at.point) / n.distance;
  return n;
}

IbClassifier::Result IbClassifier::classify(const std::vector<SurfaceMesh>& bodies, NodeFlags& flags,
                                            const ClassifyOptions& opt) {
  Result res;
  ClassificationStats& st = res.stats;
  const bool have_previous = !was_inside_.empty();
  was_inside_ = inside_;
  std::fill(inside_.begin(), inside_.end(), std::uint8_t(0));
  std::fill(near_id_.begin(), near_id_.end(), -1);
  near_.clear();
  if (opt.two_sided && int(bodies.size()) > kMaxTwoSidedBodies)
    throw std::invalid_argument(fmt::format("classify: at most {} two-sided bodies", kMaxTwoSidedBodies));
  merge_bodies(bodies);
  if (!tris_.empty()) {
    bins_.build(x_, tris_);
    on_surface_ = 1e-10 * bins_.mean_edge();
    const Aabb& sb = bins_.bounds();
    std::vector<int> comp, stack;
    for (const Block& b : blocks_) {
      ++st.blocks;
      const double ds0 = std::max(opt.search_radius, b.h);
      const Aabb reach = b.aabb.grown(ds0);
      if (!reach.overlaps(sb)) {
        ++st.blocks_outside;
        continue;
      }
      bool touched = false;
      bins_.for_each_near(reach.lo, reach.hi,
                          [&](int t) { touched = touched || bins_.triangle_box(t).overlaps(reach); });
      if (!touched) {
        // Every node is farther than ds0 from the surface: one side for the whole block.
        ++st.blocks_uniform;
        ++st.far_components;
        Method how;
        const Vec3 p0 = grid_.x(b.box.lo[0], b.box.lo[1], b.box.lo[2]);
        const bool in = ray_vote(p0, how);
        st.winding += how == Method::winding;
        if (in) {
          const std::uint8_t label = inside_label(p0, -1, opt.two_sided);
          for_each(b.box, [&](int i, int j, int k) { inside_[grid_.offset(i, j, k)] = label; });
        }
        continue;
      }
      ++st.blocks_scanned;
      // Near nodes: exact closest point and side.
      const Int3 ext{b.box.extent(0), b.box.extent(1), b.box.extent(2)};
      auto local = [&](int i, int j, int k) {
        return ((k - b.box.lo[2]) * ext[1] + (j - b.box.lo[1])) * ext[0] + (i - b.box.lo[0]);
      };
      comp.assign(std::size_t(ext[0]) * ext[1] * ext[2], -1);  // -1 far unvisited, -2 near
      for_each(b.box, [&](int i, int j, int k) {
        const Vec3 p = grid_.x(i, j, k);
        const TriangleBins::Closest c = bins_.closest(p, ds0);
        if (c.triangle < 0) return;
        ++st.near_nodes;
        comp[local(i, j, k)] = -2;
        const auto o = grid_.offset(i, j, k);
        near_id_[o] = std::int32_t(near_.size());
        near_.push_back({c.triangle, c.at});
        Method how;
        const bool in = near_side(p, near_.back(), how);
        inside_[o] = in ? inside_label(p, c.triangle, opt.two_sided) : 0;
        st.sign_test += how == Method::sign;
        st.ray_vote += how == Method::ray;
        st.winding += how == Method::winding;
        st.on_surface += how == Method::on_surface;
        if (opt.check_paper_rule) {
          const int paper = paper_rule(p, ds0);
          if (paper < 0)
            ++st.paper_rule_undecided;
          else if (paper != int(in))
            ++st.paper_rule_wrong;
        }
      });
      // Far nodes: flood fill over index neighbours inside the block, one vote per group.
      for_each(b.box, [&](int i, int j, int k) {
        if (comp[local(i, j, k)] != -1) return;
        Method how;
        const bool in = ray_vote(grid_.x(i, j, k), how);
        const std::uint8_t label = in ? inside_label(grid_.x(i, j, k), -1, opt.two_sided) : 0;
        ++st.far_components;
        st.winding += how == Method::winding;
        const int id = int(st.far_components);
        stack.assign(1, local(i, j, k));
        comp[local(i, j, k)] = id;
        while (!stack.empty()) {
          const int l = stack.back();
          stack.pop_back();
          const int li = l % ext[0], lj = (l / ext[0]) % ext[1], lk = l / (ext[0] * ext[1]);
          inside_[grid_.offset(b.box.lo[0] + li, b.box.lo[1] + lj, b.box.lo[2] + lk)] = label;
          const int nb[6][3] = {{li - 1, lj, lk}, {li + 1, lj, lk}, {li, lj - 1, lk},
                                {li, lj + 1, lk}, {li, lj, lk - 1}, {li, lj, lk + 1}};
          for (const auto& q : nb) {
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= ext[0] || q[1] >= ext[1] || q[2] >= ext[2]) continue;
            const int lq = (q[2] * ext[1] + q[1]) * ext[0] + q[0];
            if (comp[lq] != -1) continue;
            comp[lq] = id;
            stack.push_back(lq);
          }
        }
      });
    }
  }
  // Ghost sides from their owners (one halo exchange), so that the IB decision next to a rank
  // boundary or periodic seam uses exactly what the owner decided. Ghosts beyond non-periodic
  // faces are outside (the bodies lie inside the domain).
  const Box& own = grid_.owned();
  double* hv = halo_.data();
  for (std::size_t o = 0; o < inside_.size(); ++o) hv[o] = inside_[o];
  halo_.exchange();
  for (std::size_t o = 0; o < inside_.size(); ++o) inside_[o] = static_cast<std::uint8_t>(std::lround(hv[o]));
  // Flags on owned nodes: solid inside, IB outside with a solid node among the 26 neighbours;
  // two-sided: no solid nodes, IB on either side next to a node of another region.
  std::array<std::ptrdiff_t, 27> nb;
  int nn = 0;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) nb[nn++] = di * grid_.stride(0) + dj * grid_.stride(1) + dk * grid_.stride(2);
  const double* cx = grid_.coord(0).data();
  const double* cy = grid_.coord(1).data();
  const double* cz = grid_.coord(2).data();
  for_each(own, [&](int i, int j, int k) {
    if (flags(i, j, k) == NodeKind::boundary) return;
    const auto o = grid_.offset(i, j, k);
    const std::uint8_t label = inside_[o];
    const bool fresh = have_previous && was_inside_[o] && !label;
    st.fresh_nodes += fresh;
    st.dead_nodes += have_previous && !was_inside_[o] && label;
    if (label && !opt.two_sided) {
      flags.set(i, j, k, NodeKind::solid);
      ++st.solid_nodes;
      return;
    }
    const std::uint8_t region = opt.two_sided ? label : 0;
    double reach2 = -1.0;  // largest squared distance to a solid (other-region) neighbour
    for (const std::ptrdiff_t d : nb)
      if (inside_[o + d] != label) {  // one-sided: label is 0 here (inside nodes are solid)
        const Vec3 e(cx[o + d] - cx[o], cy[o + d] - cy[o], cz[o + d] - cz[o]);
        reach2 = std::max(reach2, e.squaredNorm());
      }
    // Uncovered since the last call: a near node when the body moved less than a grid edge (its
    // closest point is known); a body that jumped farther leaves plain fluid behind.
    const bool moved_across = have_previous && was_inside_[o] != label;  // one-sided: = fresh
    if (reach2 < 0 && moved_across && opt.fresh_as_ib && near_id_[o] >= 0) {
      ++st.fresh_forced;
      reach2 = 0.0;
    }
    if (reach2 < 0) {
      flags.set(i, j, k, NodeKind::fluid, region);
      return;
    }
    const Vec3 p = grid_.x(i, j, k);
    flags.set(i, j, k, NodeKind::ib, region);
    ++st.ib_nodes;
    Near c;
    if (near_id_[o] >= 0) {
      c = near_[near_id_[o]];
    } else {
      // The segment to a solid neighbour crosses the surface: the closest point is within it.
      TriangleBins::Closest q = bins_.closest(p, std::sqrt(reach2) * (1 + 1e-9) + on_surface_);
      // None there: the sides disagree with the surface, which only a self-intersecting surface
      // does (a folded membrane); the nearest point anywhere keeps the node's record valid.
      if (q.triangle < 0) q = bins_.closest_anywhere(p);
      c = {q.triangle, q.at};
    }
    res.ib_nodes.push_back(make_ib_node({i, j, k}, p, c, label != 0));
  });
  flags.exchange();
  long long* fields[] = {&st.near_nodes,     &st.sign_test,      &st.ray_vote,         &st.winding,
                         &st.on_surface,     &st.far_components, &st.blocks,           &st.blocks_outside,
                         &st.blocks_uniform, &st.blocks_scanned, &st.paper_rule_wrong, &st.paper_rule_undecided,
                         &st.ib_nodes,       &st.solid_nodes,    &st.fresh_nodes,      &st.dead_nodes,
                         &st.fresh_forced};
  std::vector<long long> sum(std::size(fields));
  for (std::size_t n = 0; n < sum.size(); ++n) sum[n] = *fields[n];
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), int(sum.size()), MPI_LONG_LONG, MPI_SUM, grid_.comm());
  for (std::size_t n = 0; n < sum.size(); ++n) *fields[n] = sum[n];
  return res;
}

}  // namespace hibmpm
