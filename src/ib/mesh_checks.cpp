#include "ib/mesh_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "ib/spatial_index.hpp"
#include "ib/triangle_geometry.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = std::uint32_t(std::min(a, b)), hi = std::uint32_t(std::max(a, b));
  return (std::uint64_t(lo) << 32) | hi;
}

struct EdgeUse {
  std::vector<int> tris;      // triangles using the edge
  std::vector<bool> forward;  // whether each traverses it from the lower to the higher vertex
};

std::unordered_map<std::uint64_t, EdgeUse> edge_uses(const SurfaceMesh& m) {
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(m.triangles.size() * 2);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
      EdgeUse& u = edges[edge_key(a, b)];
      u.tris.push_back(int(t));
      u.forward.push_back(a < b);
    }
  return edges;
}

std::string list_triangles(const SurfaceSource& src, const std::vector<int>& tris) {
  std::string s;
  for (std::size_t n = 0; n < tris.size() && n < 4; ++n) s += (n ? ", " : "") + src.triangle_label(tris[n]);
  if (tris.size() > 4) s += ", ...";
  return s;
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Every edge has two triangles here. The triangles around a vertex must form one fan, linked
// through the edges at the vertex; two fans (cubes touching at a corner) leave the inside
// ambiguous there, which the edge checks and the intersection test (it skips triangles with a
// common vertex) do not see. Union-find over the triangle corners.
void check_manifold_vertices(const SurfaceMesh& m, const SurfaceSource& src,
                             const std::unordered_map<std::uint64_t, EdgeUse>& edges) {
  const std::size_t nt = m.triangles.size();
  std::vector<int> parent(3 * nt);
  for (std::size_t c = 0; c < parent.size(); ++c) parent[c] = int(c);
  for (std::size_t t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) {
      const int v = m.triangles[t][e], w = m.triangles[t][(e + 1) % 3];
      const EdgeUse& use = edges.at(edge_key(v, w));
      const int other = use.tris[0] == int(t) ? use.tris[1] : use.tris[0];
      // Link both ends: the orientation is not yet made consistent when this runs.
      for (int end : {e, (e + 1) % 3})
        for (int f = 0; f < 3; ++f)
          if (m.triangles[other][f] == m.triangles[t][end])
            parent[find_root(parent, 3 * int(t) + end)] = find_root(parent, 3 * other + f);
    }
  // For every vertex, its first corner and the first corner in another fan.
  std::vector<int> first(m.vertices.size(), -1), other(m.vertices.size(), -1);
  for (std::size_t c = 0; c < parent.size(); ++c) {
    const int v = m.triangles[c / 3][c % 3];
    if (first[v] < 0)
      first[v] = int(c);
    else if (other[v] < 0 && find_root(parent, int(c)) != find_root(parent, first[v]))
      other[v] = int(c);
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (other[v] >= 0)
      throw InputError(
          fmt::format("{}: non-manifold vertex: the triangles around vertex {} form separate fans that meet only there "
                      "(e.g. {} and {}); the surface touches itself at that point",
                      src.name, v + 1, src.triangle_label(first[v] / 3), src.triangle_label(other[v] / 3)));
}

}  // namespace

void check_triangles(const SurfaceMesh& m, const SurfaceSource& src) {
  if (m.triangles.empty()) throw InputError(fmt::format("{}: the surface has no triangles", src.name));
  const int nv = int(m.vertices.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Tri& tri = m.triangles[t];
    for (int v : tri)
      if (v < 0 || v >= nv)
        throw InputError(fmt::format("{}: {} refers to vertex {}, but there are {} vertices", src.name,
                                     src.triangle_label(int(t)), v + 1, nv));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      throw InputError(fmt::format("{}: {} is degenerate (it uses a vertex twice: {} {} {})", src.name,
                                   src.triangle_label(int(t)), tri[0] + 1, tri[1] + 1, tri[2] + 1));
    const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const double twice_area = (b - a).cross(c - a).norm();
    if (!(twice_area > 1e-12 * longest * longest))
      throw InputError(fmt::format("{}: {} is degenerate (zero area: its vertices {} {} {} are {})", src.name,
                                   src.triangle_label(int(t)), tri[0] + 1, tri[1] + 1, tri[2] + 1,
                                   longest > 0 ? "collinear" : "coincident"));
  }
}

void check_closed_manifold(const SurfaceMesh& m, const SurfaceSource& src) {
  const auto edges = edge_uses(m);
  std::vector<std::pair<std::uint64_t, const EdgeUse*>> open, nonmanifold;
  for (const auto& [key, use] : edges) {
    if (use.tris.size() == 1) open.emplace_back(key, &use);
    if (use.tris.size() > 2) nonmanifold.emplace_back(key, &use);
  }
  // Report the first offender in triangle order, so the message is deterministic.
  auto first = [](auto& v) {
    return *std::min_element(v.begin(), v.end(), [](const auto& a, const auto& b) {
      return std::make_pair(a.second->tris[0], a.first) < std::make_pair(b.second->tris[0], b.first);
    });
  };
  auto ends = [](std::uint64_t key) { return std::make_pair(int(key >> 32) + 1, int(key & 0xffffffffu) + 1); };
  if (!nonmanifold.empty()) {
    const auto [key, use] = first(nonmanifold);
    const auto [a, b] = ends(key);
    throw InputError(
        fmt::format("{}: non-manifold edge: the edge between vertices {} and {} is shared by {} "
                    "triangles ({}); {} non-manifold edge(s) in all",
                    src.name, a, b, use->tris.size(), list_triangles(src, use->tris), nonmanifold.size()));
  }
  if (!open.empty()) {
    const auto [key, use] = first(open);
    const auto [a, b] = ends(key);
    throw InputError(
        fmt::format("{}: the surface is not closed: {} boundary edge(s) (used by one triangle only), "
                    "the first between vertices {} and {} of {}",
                    src.name, open.size(), a, b, src.triangle_label(use->tris[0])));
  }
  check_manifold_vertices(m, src, edges);
}

std::string orient_outward(SurfaceMesh& m, const SurfaceSource& src) {
  const auto edges = edge_uses(m);
  const std::size_t nt = m.triangles.size();
  std::vector<int> component(nt, -1);
  std::vector<char> flip(nt, 0);
  std::vector<int> stack;
  int ncomp = 0;
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (component[seed] >= 0) continue;
    component[seed] = ncomp;
    stack.push_back(int(seed));
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const int a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
        const EdgeUse& use = edges.at(edge_key(a, b));
        // Direction of this edge in t after t's flip; the neighbour must traverse it the other way.
        const bool t_forward = (a < b) != bool(flip[t]);
        for (std::size_t n = 0; n < use.tris.size(); ++n) {
          const int u = use.tris[n];
          if (u == t) continue;
          const bool want_flip = use.forward[n] == t_forward;
          if (component[u] < 0) {
            component[u] = ncomp;
            flip[u] = want_flip;
            stack.push_back(u);
          } else if (bool(flip[u]) != want_flip) {
            throw InputError(fmt::format("{}: the surface is not orientable (no consistent normals): {} and {}",
                                         src.name, src.triangle_label(t), src.triangle_label(u)));
          }
        }
      }
    }
    ++ncomp;
  }
  for (std::size_t t = 0; t < nt; ++t)
    if (flip[t]) std::swap(m.triangles[t][1], m.triangles[t][2]);
  // Outward: positive enclosed volume per component (about the component's first vertex, for
  // round-off).
  std::vector<double> volume(ncomp, 0.0);
  std::vector<int> origin(ncomp, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    const int c = component[t];
    if (origin[c] < 0) origin[c] = m.triangles[t][0];
    const Vec3& o = m.vertices[origin[c]];
    const Vec3 a = m.vertices[m.triangles[t][0]] - o, b = m.vertices[m.triangles[t][1]] - o,
               d = m.vertices[m.triangles[t][2]] - o;
    volume[c] += a.dot(b.cross(d)) / 6.0;
  }
  int inverted = 0;
  for (int c = 0; c < ncomp; ++c)
    if (volume[c] < 0) ++inverted;
  std::size_t changed = 0;
  int first_changed = -1;
  for (std::size_t t = 0; t < nt; ++t) {
    const bool invert = volume[component[t]] < 0;
    if (invert) std::swap(m.triangles[t][1], m.triangles[t][2]);
    if (bool(flip[t]) != invert) {
      ++changed;
      if (first_changed < 0) first_changed = int(t);
    }
  }
  if (changed == 0) return {};
  return fmt::format(
      "{}: orientation fixed: {} of {} triangles flipped so that all normals point outward "
      "(first: {}; {} of {} connected component(s) were inside out)",
      src.name, changed, nt, src.triangle_label(first_changed), inverted, ncomp);
}

void check_no_self_intersection(const SurfaceMesh& m, const SurfaceSource& src) {
  const TriangleBins bins(m.vertices, m.triangles);
  for (std::size_t ta = 0; ta < m.triangles.size(); ++ta) {
    const Tri& A = m.triangles[ta];
    const Vec3 &a0 = m.vertices[A[0]], &a1 = m.vertices[A[1]], &a2 = m.vertices[A[2]];
    const Aabb& box = bins.triangle_box(int(ta));
    int hit = -1;
    bool crossing = false;
    bins.for_each_near(box.lo, box.hi, [&](int tb) {
      if (crossing || tb <= int(ta) || !bins.triangle_box(tb).overlaps(box)) return;
      const Tri& B = m.triangles[tb];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (A[i] == B[j]) return;  // neighbours meet at their common vertex or edge
      const Vec3 &b0 = m.vertices[B[0]], &b1 = m.vertices[B[1]], &b2 = m.vertices[B[2]];
      // Orientation volumes below a relative 1e-12 of the longer triangle's edge cubed are zero.
      const double L = std::max(
          {(a1 - a0).norm(), (a2 - a1).norm(), (a0 - a2).norm(), (b1 - b0).norm(), (b2 - b1).norm(), (b0 - b2).norm()});
      const double eps = 1e-12 * L * L * L;
      const Vec3* ea[3][2] = {{&a0, &a1}, {&a1, &a2}, {&a2, &a0}};
      const Vec3* eb[3][2] = {{&b0, &b1}, {&b1, &b2}, {&b2, &b0}};
      for (int e = 0; e < 3 && !crossing; ++e)
        if (segment_crosses_triangle(*ea[e][0], *ea[e][1], b0, b1, b2, eps) ||
            segment_crosses_triangle(*eb[e][0], *eb[e][1], a0, a1, a2, eps))
          hit = tb, crossing = true;
      // Triangles without a common vertex that still meet touch: two faces or edges laid on each
      // other without welded vertices. The inside is ambiguous there, as at a crossing.
      for (int e = 0; e < 3 && hit < 0; ++e)
        if (segment_meets_triangle(*ea[e][0], *ea[e][1], b0, b1, b2) ||
            segment_meets_triangle(*eb[e][0], *eb[e][1], a0, a1, a2))
          hit = tb;
    });
    if (hit >= 0)
      throw InputError(fmt::format("{}: the surface {} itself: {} {} {}{}", src.name,
                                   crossing ? "intersects" : "touches", src.triangle_label(int(ta)),
                                   crossing ? "crosses" : "touches", src.triangle_label(hit),
                                   crossing ? ""
                                            : " without a common vertex (parts laid on each other must be "
                                              "separated or merged into one closed surface)"));
  }
}

std::string validate_surface(NamedSurface& s) {
  check_triangles(s.mesh, s.source);
  check_closed_manifold(s.mesh, s.source);
  check_no_self_intersection(s.mesh, s.source);
  return orient_outward(s.mesh, s.source);
}

void check_inside_domain(const SurfaceMesh& m, const SurfaceSource& src, const Aabb& domain) {
  const char axis[3] = {'x', 'y', 'z'};
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const Vec3& p = m.vertices[v];
    for (int d = 0; d < 3; ++d)
      if (!(p[d] > domain.lo[d] && p[d] < domain.hi[d])) {
        const Aabb b = bounding_box(m.vertices);
        throw InputError(
            fmt::format("{}: the body is not inside the domain: vertex {} has {} = {} outside the "
                        "domain's [{}, {}] (the body spans {} in [{}, {}])",
                        src.name, v + 1, axis[d], p[d], domain.lo[d], domain.hi[d], axis[d], b.lo[d], b.hi[d]));
      }
  }
}

void check_no_overlap(const std::vector<NamedSurface>& bodies) {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const SurfaceMesh &A = bodies[i].mesh, &B = bodies[j].mesh;
      const Aabb ba = bounding_box(A.vertices), bb = bounding_box(B.vertices);
      if (!ba.overlaps(bb)) continue;
      const TriangleBins binsB(B.vertices, B.triangles);
      const double tol = 1e-9 * std::max(binsB.mean_edge(), (ba.hi - ba.lo).norm() * 1e-3);
      for (std::size_t ta = 0; ta < A.triangles.size(); ++ta) {
        const Vec3 &a0 = A.vertices[A.triangles[ta][0]], &a1 = A.vertices[A.triangles[ta][1]],
                   &a2 = A.vertices[A.triangles[ta][2]];
        Aabb box;
        box.add(a0);
        box.add(a1);
        box.add(a2);
        box = box.grown(tol);
        int hit = -1;
        binsB.for_each_near(box.lo, box.hi, [&](int tb) {
          if (hit >= 0 || !binsB.triangle_box(tb).overlaps(box)) return;
          const Vec3 &b0 = B.vertices[B.triangles[tb][0]], &b1 = B.vertices[B.triangles[tb][1]],
                     &b2 = B.vertices[B.triangles[tb][2]];
          const Vec3* ea[3][2] = {{&a0, &a1}, {&a1, &a2}, {&a2, &a0}};
          const Vec3* eb[3][2] = {{&b0, &b1}, {&b1, &b2}, {&b2, &b0}};
          for (int e = 0; e < 3 && hit < 0; ++e)
            if (segment_meets_triangle(*ea[e][0], *ea[e][1], b0, b1, b2) ||
                segment_meets_triangle(*eb[e][0], *eb[e][1], a0, a1, a2))
              hit = tb;
        });
        if (hit >= 0)
          throw InputError(fmt::format("bodies overlap: {} of {} intersects {} of {}",
                                       bodies[i].source.triangle_label(int(ta)), bodies[i].source.name,
                                       bodies[j].source.triangle_label(hit), bodies[j].source.name));
      }
      // No crossing triangles: overlapping only if one body lies inside the other.
      auto inside = [](const SurfaceMesh& outer, const Vec3& p) {
        return std::abs(winding_number(outer.vertices, outer.triangles, p)) > 0.5;
      };
      if (inside(B, A.vertices[0]))
        throw InputError(
            fmt::format("bodies overlap: {} lies inside {}", bodies[i].source.name, bodies[j].source.name));
      if (inside(A, B.vertices[0]))
        throw InputError(
            fmt::format("bodies overlap: {} lies inside {}", bodies[j].source.name, bodies[i].source.name));
    }
}

}  // namespace hibmpm
