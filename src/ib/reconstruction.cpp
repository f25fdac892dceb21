#include "ib/reconstruction.hpp"

#include <mpi.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "util/errors.hpp"

namespace hibmpm {

BodyKinematics rigid_fields(const std::vector<RigidMotion>& motion) {
  BodyKinematics k;
  k.velocity = [motion](int b, const Vec3& x) { return motion.at(b).velocity_at(x); };
  k.acceleration = [motion](int b, const Vec3& x) { return motion.at(b).acceleration_at(x); };
  return k;
}

namespace {

// v = a + G (x - c): the least-squares affine fit to values given at the points x_v.
struct AffineField {
  Vec3 c = Vec3::Zero(), a = Vec3::Zero();
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  AffineField(const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
    if (v.empty()) return;
    for (std::size_t q = 0; q < x.size(); ++q) c += x[q], a += v[q];
    c /= double(x.size());
    a /= double(x.size());
    Eigen::Matrix3d xx = Eigen::Matrix3d::Zero(), vx = Eigen::Matrix3d::Zero();
    for (std::size_t q = 0; q < x.size(); ++q) {
      xx += (x[q] - c) * (x[q] - c).transpose();
      vx += (v[q] - a) * (x[q] - c).transpose();
    }
    // G xx = vx; a flat surface leaves the normal gradient undetermined: the pseudo-inverse
    // (minimum-norm) solution
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(xx);
    const double cut = 1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff();
    Eigen::Vector3d inv = Eigen::Vector3d::Zero();
    for (int d = 0; d < 3; ++d)
      if (eig.eigenvalues()[d] > cut) inv[d] = 1.0 / eig.eigenvalues()[d];
    G = vx * eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  }
  Vec3 operator()(const Vec3& x) const { return a + G * (x - c); }
};

}  // namespace

BodyKinematics body_fields(const std::vector<SurfaceMesh>& surfaces, const std::vector<RigidMotion>& motion,
                           const std::vector<VertexMotion>& vertex) {
  if (surfaces.size() != motion.size() || surfaces.size() != vertex.size())
    throw std::invalid_argument("body_fields: one surface, rigid motion and vertex motion per body");
  struct Body {
    bool deforming = false;
    RigidMotion rigid;
    std::vector<Tri> triangles;
    VertexMotion at_vertex;
    AffineField velocity, acceleration;
  };
  auto bodies = std::make_shared<std::vector<Body>>();
  for (std::size_t b = 0; b < surfaces.size(); ++b) {
    const bool deforming = !vertex[b].velocity.empty();
    if (deforming && (vertex[b].velocity.size() != surfaces[b].vertices.size() ||
                      vertex[b].acceleration.size() != surfaces[b].vertices.size()))
      throw std::invalid_argument("body_fields: one velocity and acceleration per vertex");
    const std::vector<Vec3> none;
    bodies->push_back({deforming, motion[b], deforming ? surfaces[b].triangles : std::vector<Tri>{}, vertex[b],
                       AffineField(surfaces[b].vertices, deforming ? vertex[b].velocity : none),
                       AffineField(surfaces[b].vertices, deforming ? vertex[b].acceleration : none)});
  }
  auto combine = [](const Body& body, const std::vector<Vec3>& values, int triangle, const std::array<double, 3>& w) {
    const Tri& t = body.triangles.at(triangle);
    return Vec3(w[0] * values[t[0]] + w[1] * values[t[1]] + w[2] * values[t[2]]);
  };
  BodyKinematics k;
  k.velocity = [bodies](int b, const Vec3& x) {
    const Body& body = bodies->at(b);
    return body.deforming ? body.velocity(x) : body.rigid.velocity_at(x);
  };
  k.acceleration = [bodies](int b, const Vec3& x) {
    const Body& body = bodies->at(b);
    return body.deforming ? body.acceleration(x) : body.rigid.acceleration_at(x);
  };
  k.surface_velocity = [bodies, combine](int b, int triangle, const std::array<double, 3>& w, const Vec3& x) {
    const Body& body = bodies->at(b);
    return body.deforming ? combine(body, body.at_vertex.velocity, triangle, w) : body.rigid.velocity_at(x);
  };
  k.surface_acceleration = [bodies, combine](int b, int triangle, const std::array<double, 3>& w, const Vec3& x) {
    const Body& body = bodies->at(b);
    return body.deforming ? combine(body, body.at_vertex.acceleration, triangle, w) : body.rigid.acceleration_at(x);
  };
  return k;
}

namespace {

// Trilinear shape functions of the cell corners a = i + 2 j + 4 k at local coordinates xi.
void shape(const Vec3& xi, std::array<double, 8>& N, std::array<Vec3, 8>& dN) {
  for (int a = 0; a < 8; ++a) {
    const int b[3] = {a & 1, (a >> 1) & 1, (a >> 2) & 1};
    double f[3], df[3];
    for (int d = 0; d < 3; ++d) {
      f[d] = b[d] ? xi[d] : 1.0 - xi[d];
      df[d] = b[d] ? 1.0 : -1.0;
    }
    N[a] = f[0] * f[1] * f[2];
    dN[a] = Vec3(df[0] * f[1] * f[2], f[0] * df[1] * f[2], f[0] * f[1] * df[2]);
  }
}

// Longest (shortest) edge between ghosted node (i,j,k) and its six index neighbours inside the patch.
double node_spacing(const Grid& g, const Int3& ijk, bool shortest = false) {
  const Vec3 x = g.x(ijk[0], ijk[1], ijk[2]);
  double h = shortest ? std::numeric_limits<double>::infinity() : 0.0;
  for (int d = 0; d < 3; ++d)
    for (int s = -1; s <= 1; s += 2) {
      Int3 n = ijk;
      n[d] += s;
      if (!g.ghosted().contains(n[0], n[1], n[2])) continue;
      const double e = (g.x(n[0], n[1], n[2]) - x).norm();
      h = shortest ? std::min(h, e) : std::max(h, e);
    }
  return h;
}

// p and v of q at a stencil's point (trilinear in its host cell).
void sample_state(const FlowState& q, const CellStencil& st, double& p, Vec3& v) {
  p = 0.0;
  v.setZero();
  for (int a = 0; a < 8; ++a) {
    const auto o = st.offset[a];
    p += st.weight[a] * q.p.data()[o];
    v += st.weight[a] * Vec3(q.u.data()[o], q.v.data()[o], q.w.data()[o]);
  }
}

// The cell's 8 nodes are fluid (fluid_only) or usable, and all lie in the IB node's region (the
// same side of a two-sided body).
bool kinds_ok(const NodeFlags& flags, const CellStencil& st, bool fluid_only, std::uint8_t region) {
  for (int a = 0; a < 8; ++a) {
    const auto k = flags.data()[st.offset[a]];
    if (fluid_only ? k != std::uint8_t(NodeKind::fluid) : !flags.valid(st.offset[a])) return false;
    if (flags.region(st.offset[a]) != region && k != std::uint8_t(NodeKind::boundary)) return false;
  }
  return true;
}

// The 4^3 cells whose lower corner lies within 2 index steps of a node, as offsets of that
// corner, nearest cell centre first. Ties keep the k, j, i loop order: a fixed order gives a
// deterministic choice on shared faces, where the interpolants of both cells agree anyway.
// Built once instead of sorted at every probe (a tenth of the stencil build).
constexpr std::array<Int3, 64> kNearCellsFirst = [] {
  std::array<std::pair<int, int>, 64> key{};  // (squared distance in half steps, loop position)
  int n = 0;
  for (int c = -2; c < 2; ++c)
    for (int b = -2; b < 2; ++b)
      for (int a = -2; a < 2; ++a, ++n)
        key[n] = {(2 * a + 1) * (2 * a + 1) + (2 * b + 1) * (2 * b + 1) + (2 * c + 1) * (2 * c + 1), n};
  std::sort(key.begin(), key.end());
  std::array<Int3, 64> cells{};
  for (int m = 0; m < 64; ++m) cells[m] = {key[m].second % 4 - 2, key[m].second / 4 % 4 - 2, key[m].second / 16 - 2};
  return cells;
}();

// The curvature H of the curved profile's map xi = s / (1 + H s): the wall's mean curvature on
// the node's side (the triangle's normal points out of the body; a node inside a two-sided body
// sees the wall concave). Only a wall that bulges into the node's fluid is mapped: the flow
// outside a sphere is a series in 1/r, the flow inside one (a capsule's) a series in r, which s
// itself fits. H s stays below 2 on the probe line, so xi stays a well-spread increasing
// function of s at tight bends and sharp tips.
double curved_profile_curvature(const IbReconstruction::Target& t, const SurfaceMesh& body,
                                const std::vector<double>& curvature) {
  if (t.triangle < 0) return 0.0;
  const Vec3 outward = triangle_normal(body.vertices, body.triangles[t.triangle]);
  const double side = outward.dot(t.normal) >= 0.0 ? 1.0 : -1.0;
  return std::clamp(side * curvature[t.triangle], 0.0, 2.0 / t.s_2);
}

}  // namespace

const char* profile_name(ReconstructionOptions::Profile p) {
  switch (p) {
    case ReconstructionOptions::Profile::linear: return "linear";
    case ReconstructionOptions::Profile::quadratic: return "quadratic";
    case ReconstructionOptions::Profile::curved: return "curved";
  }
  return "?";
}

CellStencil locate_in_cells(const Grid& g, const Int3& near, const Vec3& p) {
  CellStencil out;
  const Box& gb = g.ghosted();
  std::array<double, 8> N;
  std::array<Vec3, 8> dN;
  std::array<Vec3, 8> xc;
  for (const Int3& d : kNearCellsFirst) {
    const Int3 lo{near[0] + d[0], near[1] + d[1], near[2] + d[2]};
    if (!gb.contains(lo[0], lo[1], lo[2]) || !gb.contains(lo[0] + 1, lo[1] + 1, lo[2] + 1)) continue;
    Aabb box;
    for (int q = 0; q < 8; ++q) {
      xc[q] = g.x(lo[0] + (q & 1), lo[1] + ((q >> 1) & 1), lo[2] + ((q >> 2) & 1));
      box.add(xc[q]);
    }
    const double tol = 1e-10 * (box.hi - box.lo).norm();
    if (((p.array() < box.lo.array() - tol) || (p.array() > box.hi.array() + tol)).any()) continue;
    Vec3 xi(0.5, 0.5, 0.5);
    bool ok = false;
    for (int it = 0; it < 30; ++it) {
      shape(xi, N, dN);
      Vec3 r = -p;
      Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
      for (int q = 0; q < 8; ++q) {
        r += N[q] * xc[q];
        J += xc[q] * dN[q].transpose();
      }
      const Vec3 dxi = J.fullPivLu().solve(-r);
      xi += dxi;
      if (!xi.allFinite() || xi.cwiseAbs().maxCoeff() > 10.0) break;
      if (dxi.cwiseAbs().maxCoeff() < 1e-14) {
        ok = true;
        break;
      }
    }
    if (!ok || (xi.array() < -1e-10).any() || (xi.array() > 1.0 + 1e-10).any()) continue;
    xi = xi.cwiseMax(0.0).cwiseMin(1.0);
    shape(xi, N, dN);
    for (int q = 0; q < 8; ++q) {
      out.offset[q] = g.offset(lo[0] + (q & 1), lo[1] + ((q >> 1) & 1), lo[2] + ((q >> 2) & 1));
      out.weight[q] = N[q];
    }
    out.corner = lo;
    out.valid = true;
    return out;
  }
  return out;
}

IbReconstruction::IbReconstruction(const Grid& grid, const NodeFlags& flags, const std::vector<SurfaceMesh>& bodies,
                                   const std::vector<IbNode>& ib_nodes, const ReconstructionOptions& opt)
    : grid_(grid), viscous_pressure_(opt.viscous_pressure) {
  const Grid& g = grid_;
  ReconstructionStats local;
  std::vector<std::vector<double>> curvature(bodies.size());
  if (opt.profile == ReconstructionOptions::Profile::curved)
    for (std::size_t b = 0; b < bodies.size(); ++b) curvature[b] = triangle_mean_curvature(bodies[b]);
  targets_.reserve(ib_nodes.size());
  for (const IbNode& ib : ib_nodes) {
    Target t;
    t.node = g.offset(ib.ijk[0], ib.ijk[1], ib.ijk[2]);
    const std::uint8_t region = flags.region(t.node);
    t.body = ib.body;
    t.x_g = ib.point;
    t.triangle = ib.triangle;
    t.weights = ib.weights;
    const Vec3 xb = g.x(ib.ijk[0], ib.ijk[1], ib.ijk[2]);
    // the shortest edge: a probe of length <= 2 h_b stays within two index steps (ghost layers)
    const double hb = node_spacing(g, ib.ijk, true);
    t.d_b = (xb - ib.point).norm();
    // NUMERICS §2.5: the direction x_G -> x_b (= the triangle normal where the projection exists,
    // the paper's fallback line to the nearest surface point where it does not).
    t.normal = t.d_b > 1e-12 * hb ? Vec3((xb - ib.point) / t.d_b) : ib.normal;
    if (!ib.projection) ++local.fallback;
    CellStencil second;
    double s_second = 0.0;
    bool found = false;
    for (double lam = opt.probe_start; lam <= opt.probe_max + 1e-12; lam += opt.probe_step) {
      const double s = t.d_b + lam * hb;
      const CellStencil st = locate_in_cells(g, ib.ijk, t.x_g + s * t.normal);
      if (!st.valid) continue;
      // the IB node itself may sit in the cell of its own probe: then it is not all-fluid
      if (kinds_ok(flags, st, true, region) || (!opt.require_all_fluid && kinds_ok(flags, st, false, region))) {
        t.stencil = st;
        t.s_c = s;
        found = true;
        break;
      }
      if (!second.valid && kinds_ok(flags, st, false, region)) {
        second = st;
        s_second = s;
      }
    }
    if (found) {
      ++local.all_fluid;
    } else if (second.valid) {
      t.stencil = second;
      t.s_c = s_second;
      ++local.with_ib;
    } else {
      t.s_c = t.d_b;
      ++local.no_stencil;
    }
    if (opt.profile != ReconstructionOptions::Profile::linear && t.stencil.valid) {
      t.s_2 = 2.0 * t.s_c - t.d_b;
      t.stencil_2 = locate_in_cells(g, ib.ijk, t.x_g + t.s_2 * t.normal);
      if (t.stencil_2.valid && !kinds_ok(flags, t.stencil_2, false, region)) t.stencil_2.valid = false;
      if (!t.stencil_2.valid) ++local.linear_only;
    }
    if (opt.profile == ReconstructionOptions::Profile::curved && t.stencil_2.valid)
      t.curvature = curved_profile_curvature(t, bodies[t.body], curvature[t.body]);
    local.max_probe_over_h = std::max(local.max_probe_over_h, (t.s_c - t.d_b) / hb);
    targets_.push_back(t);
  }
  local.ib_nodes = static_cast<long long>(ib_nodes.size());

  // Solid nodes near a body get that body's velocity (NUMERICS §2.9 field extension): the body
  // with the nearest surface point within 3 grid spacings; deeper nodes only when there is one body.
  std::vector<TriangleBins> bins;
  bins.reserve(bodies.size());
  for (const SurfaceMesh& b : bodies) bins.emplace_back(b.vertices, b.triangles);
  for_each(g.owned(), [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    if (flags(i, j, k) != NodeKind::solid) return;
    const Vec3 x = g.x(i, j, k);
    const double radius = 3.0 * node_spacing(g, {i, j, k});
    int best = -1;
    double dbest = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < bins.size(); ++b) {
      const TriangleBins::Closest c = bins[b].closest(x, radius);
      if (c.triangle >= 0 && c.at.distance2 < dbest) {
        dbest = c.at.distance2;
        best = static_cast<int>(b);
      }
    }
    if (best < 0 && bodies.size() == 1) best = 0;
    if (best >= 0) solids_.push_back({o, best, x});
  });
  local.solid_set = static_cast<long long>(solids_.size());

  long long cnt[7] = {local.ib_nodes, local.all_fluid, local.with_ib,    local.no_stencil,
                      local.fallback, local.solid_set, local.linear_only};
  long long sum[7];
  MPI_Allreduce(cnt, sum, 7, MPI_LONG_LONG, MPI_SUM, g.comm());
  stats_.linear_only = sum[6];
  stats_.ib_nodes = sum[0];
  stats_.all_fluid = sum[1];
  stats_.with_ib = sum[2];
  stats_.no_stencil = sum[3];
  stats_.fallback = sum[4];
  stats_.solid_set = sum[5];
  MPI_Allreduce(&local.max_probe_over_h, &stats_.max_probe_over_h, 1, MPI_DOUBLE, MPI_MAX, g.comm());
  buffer_.resize(targets_.size());
}

void IbReconstruction::apply(FlowState& q) const {
  if (!kin_.velocity) throw std::logic_error("IbReconstruction::apply: no body kinematics set");
  for (std::size_t n = 0; n < targets_.size(); ++n) {
    const Target& t = targets_[n];
    const Vec3 ug = kin_.wall_velocity(t.body, t.triangle, t.weights, t.x_g);
    if (!t.stencil.valid) {
      buffer_[n] = {q.p.data()[t.node], ug[0], ug[1], ug[2]};
      continue;
    }
    double pc, p2, viscous_dpdn = 0.0;
    Vec3 uc, u2;
    sample_state(q, t.stencil, pc, uc);
    Vec3 ub;
    if (t.stencil_2.valid) {
      // NUMERICS §2.6 quadratic, in w = u - u_G along the normal line, in the profile's coordinate
      // xi (s from x_G, or its curvature-mapped value).
      sample_state(q, t.stencil_2, p2, u2);
      const Vec3 w1 = uc - ug, w2 = u2 - ug;
      const double wn1 = w1.dot(t.normal), wn2 = w2.dot(t.normal);
      const Vec3 wt1 = w1 - wn1 * t.normal, wt2 = w2 - wn2 * t.normal;
      // the curved profile's map, faded beyond the Oseen distance (the struct's comment)
      const double nu = inverse_reynolds_;
      const double H = t.curvature > 0.0 && nu > 0.0 ? t.curvature * nu / (nu + wt2.norm() * t.s_2) : 0.0;
      const double xb = t.d_b / (1.0 + H * t.d_b), x1 = t.s_c / (1.0 + H * t.s_c), x2 = t.s_2 / (1.0 + H * t.s_2);
      const Vec3 b = (wt2 / x2 - wt1 / x1) / (x2 - x1);
      const Vec3 a = wt1 / x1 - b * x1;
      const double r = xb / x1;
      ub = ug + xb * a + xb * xb * b + wn1 * r * r * t.normal;
      if (viscous_pressure_) viscous_dpdn = inverse_reynolds_ * 2.0 * wn1 / (t.s_c * t.s_c);
    } else {
      // NUMERICS §2.6 linear: u_b = u_G + d_b / s_c (u_c - u_G)
      ub = ug + (t.d_b / t.s_c) * (uc - ug);
    }
    // NUMERICS §2.7: dp/dn = -a . n (+ the viscous term)  =>  p_b = p_c - dp/dn (s_c - d_b)
    double pb = pc;
    pb += (kin_.wall_acceleration(t.body, t.triangle, t.weights, t.x_g).dot(t.normal) - viscous_dpdn) * (t.s_c - t.d_b);
    buffer_[n] = {pb, ub[0], ub[1], ub[2]};
  }
  for (std::size_t n = 0; n < targets_.size(); ++n)
    for (int c = 0; c < 4; ++c) q[c].data()[targets_[n].node] = buffer_[n][c];
  for (const SolidNode& s : solids_) {
    const Vec3 v = kin_.velocity(s.body, s.x);
    for (int c = 0; c < 3; ++c) q[c + 1].data()[s.node] = v[c];
  }
}

// ------------------------------------------------------------------ forces ---

SurfaceTraction surface_traction(const Grid& g, const NodeFlags& flags, const FlowState& q, const SurfaceMesh& body,
                                 int body_index, const BodyKinematics& kin, double reynolds, const Vec3& center,
                                 double probe) {
  const std::size_t M = body.triangles.size();
  if (g.node_count() > std::numeric_limits<int>::max())
    throw std::invalid_argument("surface_traction: global node indices must fit in an int (MPI_DOUBLE_INT)");
  SurfaceTraction out;
  out.traction.assign(M, Vec3::Zero());
  out.pressure.assign(M, 0.0);
  // One probe spacing for the whole body (rank independent): the longest grid edge h at the
  // owned nodes within the body's bounding box grown by 3 h, maximised over the ranks; the
  // smallest such h, grown from the edges inside the box itself (the grid may be stretched far
  // from the body, so the longest edge of the grid is no guide).
  const Aabb bb = bounding_box(body.vertices);
  auto longest_edge_in = [&](const Aabb& box) {
    double e = 0.0;
    for_each(g.owned(), [&](int i, int j, int k) {
      const Vec3 x = g.x(i, j, k);
      if ((x.array() >= box.lo.array()).all() && (x.array() <= box.hi.array()).all())
        e = std::max(e, node_spacing(g, {i, j, k}));
    });
    MPI_Allreduce(MPI_IN_PLACE, &e, 1, MPI_DOUBLE, MPI_MAX, g.comm());
    return e;
  };
  double h = longest_edge_in(bb);
  for (double r = std::max((bb.hi - bb.lo).norm(), 1e-12); h == 0.0 && r < 1e300; r *= 2.0)
    h = longest_edge_in(bb.grown(r));  // a body smaller than a cell
  for (int it = 0; it < 50; ++it) {
    const double hn = longest_edge_in(bb.grown(3.0 * h));
    if (!(hn > h)) break;
    h = hn;
  }
  const double d = probe * h;
  out.probe_distance = d;

  // Buckets (edge h) of the owned nodes within the grown box: the probes lie inside it and the
  // nearest node to a point of a cell with edges <= h is in the 27 buckets around it.
  const Aabb ob = bb.grown(3.0 * h);
  const double cell = std::max(h, 1e-300);
  Int3 nb;
  for (int a = 0; a < 3; ++a) nb[a] = std::max(1, static_cast<int>(std::ceil((ob.hi[a] - ob.lo[a]) / cell)) + 1);
  std::vector<std::vector<Int3>> bucket(static_cast<std::size_t>(nb[0]) * nb[1] * nb[2]);
  auto bucket_of = [&](const Vec3& x, Int3& b) {
    for (int a = 0; a < 3; ++a) b[a] = static_cast<int>(std::floor((x[a] - ob.lo[a]) / cell));
  };
  auto bid = [&](const Int3& b) { return (static_cast<std::size_t>(b[2]) * nb[1] + b[1]) * nb[0] + b[0]; };
  for_each(g.owned(), [&](int i, int j, int k) {
    const Vec3 x = g.x(i, j, k);
    if (!((x.array() >= ob.lo.array()).all() && (x.array() <= ob.hi.array()).all())) return;
    Int3 b;
    bucket_of(x, b);
    for (int a = 0; a < 3; ++a) b[a] = std::clamp(b[a], 0, nb[a] - 1);
    bucket[bid(b)].push_back({i, j, k});
  });
  const Int3 n = g.n();
  auto nearest = [&](const Vec3& p, Int3& best, double& dbest) {
    dbest = std::numeric_limits<double>::infinity();
    Int3 b0;
    bucket_of(p, b0);
    for (int c = b0[2] - 1; c <= b0[2] + 1; ++c)
      for (int b = b0[1] - 1; b <= b0[1] + 1; ++b)
        for (int a = b0[0] - 1; a <= b0[0] + 1; ++a) {
          if (a < 0 || b < 0 || c < 0 || a >= nb[0] || b >= nb[1] || c >= nb[2]) continue;
          for (const Int3& ijk : bucket[bid({a, b, c})]) {
            const double dd = (g.x(ijk[0], ijk[1], ijk[2]) - p).squaredNorm();
            const long long gi = (1LL * ijk[2] * n[1] + ijk[1]) * n[0] + ijk[0];
            const long long gb = (1LL * best[2] * n[1] + best[1]) * n[0] + best[0];
            if (dd < dbest || (dd == dbest && gi < gb)) {
              dbest = dd;
              best = ijk;
            }
          }
        }
  };

  // Two-sided bodies (NUMERICS §2.4) are probed on both sides: the load is the jump
  // sigma_out n - sigma_in n (§2.11 item 7), each side's traction taken with the normal into
  // its own fluid, region 0 outside and 1 + body inside.
  const int sides = flags.region_count() > 1 ? 2 : 1;
  // Claim: per side, the rank owning the nearest node to the first probe (ties: lowest global index).
  std::vector<Vec3> x1(sides * M), nm(sides * M), xm(M);
  std::vector<Int3> near_node(sides * M);
  struct DI {
    double d;
    int i;
  };
  std::vector<DI> mine(sides * M), glob(sides * M);
  for (std::size_t m = 0; m < M; ++m) {
    const Tri& t = body.triangles[m];
    xm[m] = (body.vertices[t[0]] + body.vertices[t[1]] + body.vertices[t[2]]) / 3.0;
    for (int side = 0; side < sides; ++side) {
      const std::size_t e = side * M + m;
      nm[e] = (side == 0 ? 1.0 : -1.0) * triangle_normal(body.vertices, t);
      x1[e] = xm[m] + d * nm[e];
      double dd;
      near_node[e] = {0, 0, 0};
      nearest(x1[e], near_node[e], dd);
      const long long gi = (1LL * near_node[e][2] * n[1] + near_node[e][1]) * n[0] + near_node[e][0];
      mine[e] = {std::isfinite(dd) ? dd : std::numeric_limits<double>::max(),
                 std::isfinite(dd) ? static_cast<int>(gi) : std::numeric_limits<int>::max()};
    }
  }
  MPI_Allreduce(mine.data(), glob.data(), static_cast<int>(sides * M), MPI_DOUBLE_INT, MPI_MINLOC, g.comm());
  // MINLOC breaks distance ties by the smaller index: exactly the rule above.
  std::vector<double> buf(4 * M, 0.0);
  long long located[2] = {0, 0};
  const double inv_re = 1.0 / reynolds;
  const std::array<double, 3> centroid{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  // The viscous stress of the body's own field, (grad v + grad v^T) n: zero for rigid motion,
  // the strain rate of the affine extension for a deforming body (central differences are exact
  // for it), so that w = v - v_body carries only what the wall does not.
  Eigen::Matrix3d grad = Eigen::Matrix3d::Zero();
  for (int j = 0; j < 3; ++j)
    grad.col(j) =
        (kin.velocity(body_index, center + d * Vec3::Unit(j)) - kin.velocity(body_index, center - d * Vec3::Unit(j))) /
        (2.0 * d);
  const Eigen::Matrix3d body_strain = grad + grad.transpose();
  for (std::size_t e = 0; e < sides * M; ++e) {
    if (glob[e].i != mine[e].i || glob[e].d != mine[e].d || mine[e].d == std::numeric_limits<double>::max()) continue;
    const std::size_t m = e % M;
    const int side = static_cast<int>(e / M);
    const std::uint8_t region = side == 0 ? 0 : static_cast<std::uint8_t>(1 + body_index);
    // A cell at distance d from an inclined or curved surface may still hold a node of the
    // other side (its corners lie up to sqrt(3) h from the probe): step out until it does not.
    double de = d;
    Vec3 xe = x1[e];
    CellStencil s1 = locate_in_cells(g, near_node[e], xe);
    for (int k = 1; k <= 4 && !(s1.valid && kinds_ok(flags, s1, false, region)); ++k) {
      de = d * (1.0 + 0.2 * k);
      xe = xm[m] + de * nm[e];
      s1 = locate_in_cells(g, near_node[e], xe);
    }
    if (!s1.valid || !kinds_ok(flags, s1, false, region)) continue;
    const Vec3 x2 = xm[m] + 2.0 * de * nm[e];
    const CellStencil s2 = locate_in_cells(g, near_node[e], x2);
    const bool two = s2.valid && kinds_ok(flags, s2, false, region);
    double p1, p2;
    Vec3 v1, v2;
    sample_state(q, s1, p1, v1);
    // Relative to the body's own velocity field at the probe points (rigid motion has no
    // strain rate): w = v - v_body vanishes on the wall and div w = 0 gives dw_n/dn = 0, so the
    // viscous traction is Re^-1 dw_t/dn exactly. (v1 - u_G) of NUMERICS §2.11 would miss the
    // -omega x n term of a rotating body. A deforming body's field off the surface is an
    // extension, shifted here to the wall's own velocity at the centroid.
    const Vec3 shift = kin.wall_velocity(body_index, int(m), centroid, xm[m]) - kin.velocity(body_index, xm[m]);
    auto relative = [&](const Vec3& v, const Vec3& x) { return Vec3(v - kin.velocity(body_index, x) - shift); };
    Vec3 dvdn = relative(v1, xe) / de;
    if (two) {
      sample_state(q, s2, p2, v2);
      dvdn = (4.0 * relative(v1, xe) - relative(v2, x2)) / (2.0 * de);
    }
    const Vec3 dvt = dvdn - dvdn.dot(nm[e]) * nm[e];
    const double pw = p1 + kin.wall_acceleration(body_index, int(m), centroid, xm[m]).dot(nm[e]) * de;
    const Vec3 t = -pw * nm[e] + inv_re * (dvt + body_strain * nm[e]);
    buf[4 * m] += side == 0 ? pw : -pw;  // the pressure jump p_out - p_in on a two-sided body
    for (int c = 0; c < 3; ++c) buf[4 * m + 1 + c] += t[c];
    ++located[side];
  }
  MPI_Allreduce(MPI_IN_PLACE, buf.data(), static_cast<int>(4 * M), MPI_DOUBLE, MPI_SUM, g.comm());
  MPI_Allreduce(&located[0], &out.located, 1, MPI_LONG_LONG, MPI_SUM, g.comm());
  MPI_Allreduce(&located[1], &out.located_inside, 1, MPI_LONG_LONG, MPI_SUM, g.comm());
  for (std::size_t m = 0; m < M; ++m) {
    out.pressure[m] = buf[4 * m];
    out.traction[m] = Vec3(buf[4 * m + 1], buf[4 * m + 2], buf[4 * m + 3]);
    const Vec3 f = out.traction[m] * triangle_area(body.vertices, body.triangles[m]);
    out.force += f;
    out.torque += (xm[m] - center).cross(f);
  }
  return out;
}

}  // namespace hibmpm
