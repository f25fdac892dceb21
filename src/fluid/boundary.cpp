#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fluid/boundary_apply.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "util/errors.hpp"

namespace hibmpm {

const char* to_string(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::periodic: return "periodic";
    case BoundaryKind::no_slip: return "no_slip";
    case BoundaryKind::moving_wall: return "moving_wall";
    case BoundaryKind::inflow_uniform: return "inflow_uniform";
    case BoundaryKind::inflow_parabolic: return "inflow_parabolic";
    case BoundaryKind::outflow: return "outflow";
    case BoundaryKind::convective_outflow: return "convective_outflow";
    case BoundaryKind::slip: return "slip";
  }
  return "?";
}

BoundaryConditions BoundaryConditions::all(const std::array<bool, 3>& periodic, BoundaryKind kind) {
  BoundaryConditions b;
  for (int f = 0; f < 6; ++f) b.face[f].kind = periodic[f / 2] ? BoundaryKind::periodic : kind;
  return b;
}

namespace {

bool dirichlet_velocity(BoundaryKind k) {
  return k == BoundaryKind::no_slip || k == BoundaryKind::moving_wall || k == BoundaryKind::inflow_uniform ||
         k == BoundaryKind::inflow_parabolic;
}

// Nodes of face (d, side) held on this rank: the boundary plane, transversely
// the owned nodes plus one ghost layer, clipped to the domain.
bool face_box(const Grid& g, int d, int side, Box& b) {
  const int bnode = side == 0 ? 0 : g.n()[d] - 1;
  const Box& gh = g.ghosted();
  if (bnode < gh.lo[d] || bnode >= gh.hi[d]) return false;
  b = gh.shrunk(1, 1);
  for (int t = 0; t < 3; ++t) {
    if (t == d || g.periodic(t)) continue;
    b.lo[t] = std::max(b.lo[t], 0);
    b.hi[t] = std::min(b.hi[t], g.n()[t]);
  }
  b.lo[d] = bnode;
  b.hi[d] = bnode + 1;
  return b.extent(0) > 0 && b.extent(1) > 0 && b.extent(2) > 0;
}

}  // namespace

BoundaryApplier::BoundaryApplier(const Grid& g, const Metrics& m, const BoundaryConditions& bcs)
    : grid_(&g), metrics_(&m) {
  for (int f = 0; f < 6; ++f) {
    const int d = f / 2;
    const bool per = bcs.face[f].kind == BoundaryKind::periodic;
    if (per != g.periodic(d))
      throw InputError(fmt::format("fluid boundary face {} (direction {}, {} end): condition '{}' but the grid is {}",
                                   f, d, f % 2 ? "high" : "low", to_string(bcs.face[f].kind),
                                   g.periodic(d) ? "periodic there (use 'periodic')" : "not periodic there"));
    if (!per && g.n()[d] < 3)
      throw InputError(fmt::format("fluid boundary face {}: needs at least 3 nodes in direction {}", f, d));
    if (bcs.face[f].kind != BoundaryKind::inflow_parabolic) continue;
    // NUMERICS §1.8 parabolic inflow: s_t from the face's extent in coordinate t.
    profile_[f] = std::make_unique<Field>(g, fmt::format("inflow_profile{}", f), 1.0);
    const int side = f % 2;
    const int bnode = side == 0 ? 0 : g.n()[d] - 1;
    for (int t = 0; t < 3; ++t) {
      if (t == d || g.periodic(t)) continue;
      double lo = std::numeric_limits<double>::max(), hi = -lo;
      Box ob = g.owned();
      if (bnode >= ob.lo[d] && bnode < ob.hi[d]) {
        ob.lo[d] = bnode;
        ob.hi[d] = bnode + 1;
        for_each(ob, [&](int i, int j, int k) {
          lo = std::min(lo, g.x(i, j, k)[t]);
          hi = std::max(hi, g.x(i, j, k)[t]);
        });
      }
      double glo, ghi;
      MPI_Allreduce(&lo, &glo, 1, MPI_DOUBLE, MPI_MIN, g.comm());
      MPI_Allreduce(&hi, &ghi, 1, MPI_DOUBLE, MPI_MAX, g.comm());
      Box fb;
      if (!face_box(g, d, side, fb)) continue;
      for_each(fb, [&](int i, int j, int k) {
        const double s = (g.x(i, j, k)[t] - glo) / (ghi - glo);
        (*profile_[f])(i, j, k) *= 4.0 * s * (1.0 - s);
      });
    }
  }
}

void BoundaryApplier::begin_step(const BoundaryConditions& bcs, const FlowState& qn) {
  const Grid& g = *grid_;
  for (int f = 0; f < 6; ++f) {
    const BoundaryCondition& bc = bcs.face[f];
    if (bc.kind != BoundaryKind::convective_outflow) continue;
    if (bc.convective_speed > 0.0) {
      convective_speed_[f] = bc.convective_speed;
      continue;
    }
    // Mean outward normal velocity over the face at level n.
    const int d = f / 2, side = f % 2;
    const int bnode = side == 0 ? 0 : g.n()[d] - 1;
    double sum[2] = {0.0, 0.0}, all[2];
    Box ob = g.owned();
    if (bnode >= ob.lo[d] && bnode < ob.hi[d]) {
      ob.lo[d] = bnode;
      ob.hi[d] = bnode + 1;
      const double sgn = side == 0 ? -1.0 : 1.0;
      for_each(ob, [&](int i, int j, int k) {
        Int3 fp{i, j, k};
        if (side == 1) fp[d] -= 1;
        Vec3 s;
        for (int c = 0; c < 3; ++c) s[c] = metrics_->face_area[d][c](fp[0], fp[1], fp[2]);
        const Vec3 vel(qn.u(i, j, k), qn.v(i, j, k), qn.w(i, j, k));
        sum[0] += sgn * vel.dot(s) / s.norm();
        sum[1] += 1.0;
      });
    }
    MPI_Allreduce(sum, all, 2, MPI_DOUBLE, MPI_SUM, g.comm());
    convective_speed_[f] = all[1] > 0 ? std::max(0.0, all[0] / all[1]) : 0.0;
  }
}

// NUMERICS §1.8 boundary conditions, one face
void BoundaryApplier::apply_face(int f, const BoundaryCondition& bc, const BdfCoefficients& bdf, const FlowState* qn,
                                 const FlowState* qnm1, FlowState& q) const {
  const Grid& g = *grid_;
  const int d = f / 2, side = f % 2;
  Box fb;
  if (!face_box(g, d, side, fb)) return;
  const std::ptrdiff_t in = (side == 0 ? 1 : -1) * g.stride(d);  // towards the interior
  double* P = q.p.data();
  double* X[3] = {q.u.data(), q.v.data(), q.w.data()};
  const double* xc[3] = {g.coord(0).data(), g.coord(1).data(), g.coord(2).data()};
  auto pos = [&](std::ptrdiff_t o) { return Vec3(xc[0][o], xc[1][o], xc[2][o]); };
  // Second-order one-sided condition dA/dn = 0 at the boundary node o along
  // the grid line into the domain, for non-uniform spacing h1 = |x1 - x0|,
  // h2 = |x2 - x0| (uniform: A0 = (4 A1 - A2)/3).
  auto extrap = [&](double* a, std::ptrdiff_t o) {
    const double h1 = (pos(o + in) - pos(o)).norm(), h2 = (pos(o + 2 * in) - pos(o)).norm();
    const double c1 = h2 / (h1 * (h2 - h1)), c2 = h1 / (h2 * (h2 - h1)), c0 = (h1 + h2) / (h1 * h2);
    a[o] = (c1 * a[o + in] - c2 * a[o + 2 * in]) / c0;
  };
  // Pressure at boundaries with a prescribed velocity: linear extrapolation
  // along the grid line, A0 = A1 + (A1 - A2) h1 / (h2 - h1). Its value error is
  // O(h^2) whatever dp/dn is; a zero-gradient condition there is off by
  // O(h dp/dn) and puts an O(1) error into the pressure gradient of the first
  // interior node, which made the lid-driven cavity first order (docs/theory.md §9).
  auto extrap_linear = [&](double* a, std::ptrdiff_t o) {
    const double h1 = (pos(o + in) - pos(o)).norm(), h2 = (pos(o + 2 * in) - pos(o)).norm();
    a[o] = a[o + in] + (a[o + in] - a[o + 2 * in]) * h1 / (h2 - h1);
  };
  for_each(fb, [&](int i, int j, int k) {
    const std::ptrdiff_t o = g.offset(i, j, k);
    switch (bc.kind) {
      case BoundaryKind::periodic: return;
      case BoundaryKind::no_slip:
        for (int c = 0; c < 3; ++c) X[c][o] = 0.0;
        extrap_linear(P, o);
        return;
      case BoundaryKind::moving_wall: {
        const Vec3 vw = bc.velocity + bc.angular_velocity.cross(pos(o) - bc.center);
        for (int c = 0; c < 3; ++c) X[c][o] = vw[c];
        extrap_linear(P, o);
        return;
      }
      case BoundaryKind::inflow_uniform:
        for (int c = 0; c < 3; ++c) X[c][o] = bc.velocity[c];
        extrap_linear(P, o);
        return;
      case BoundaryKind::inflow_parabolic: {
        const double s = profile_[f]->data()[o];
        for (int c = 0; c < 3; ++c) X[c][o] = s * bc.velocity[c];
        extrap_linear(P, o);
        return;
      }
      case BoundaryKind::outflow:
        for (int c = 0; c < 3; ++c) extrap(X[c], o);
        P[o] = bc.pressure;
        return;
      case BoundaryKind::convective_outflow: {
        if (bdf.steady() || qn == nullptr) {
          for (int c = 0; c < 3; ++c) X[c][o] = X[c][o + in];
        } else {
          const Vec3 x1(g.coord(0).data()[o + in], g.coord(1).data()[o + in], g.coord(2).data()[o + in]);
          const Vec3 dx = g.x(i, j, k) - x1;
          const double uc_h = convective_speed_[f] / dx.norm();
          for (int c = 0; c < 3; ++c) {
            const double hist = bdf.a1 * (*qn)[c + 1].data()[o] + (qnm1 ? bdf.a2 * (*qnm1)[c + 1].data()[o] : 0.0);
            X[c][o] = (uc_h * X[c][o + in] - hist) / (bdf.a0 + uc_h);
          }
        }
        P[o] = bc.pressure;
        return;
      }
      case BoundaryKind::slip: {
        const std::ptrdiff_t fo = side == 0 ? o : o - g.stride(d);
        Vec3 n(metrics_->face_area[d][0].data()[fo], metrics_->face_area[d][1].data()[fo],
               metrics_->face_area[d][2].data()[fo]);
        n.normalize();
        Vec3 v;
        for (int c = 0; c < 3; ++c) {
          extrap(X[c], o);
          v[c] = X[c][o];
        }
        v -= v.dot(n) * n;
        for (int c = 0; c < 3; ++c) X[c][o] = v[c];
        extrap(P, o);
        return;
      }
    }
  });
}

void BoundaryApplier::apply(const BoundaryConditions& bcs, const BdfCoefficients& bdf, const FlowState* qn,
                            const FlowState* qnm1, FlowState& q) const {
  // Weak conditions first, then prescribed velocities (inflow, moving, fixed
  // walls), so that edges and corners take the stationary-wall value.
  for (int f = 0; f < 6; ++f)
    if (!dirichlet_velocity(bcs.face[f].kind)) apply_face(f, bcs.face[f], bdf, qn, qnm1, q);
  for (BoundaryKind k : {BoundaryKind::inflow_uniform, BoundaryKind::inflow_parabolic, BoundaryKind::moving_wall,
                         BoundaryKind::no_slip})
    for (int f = 0; f < 6; ++f)
      if (bcs.face[f].kind == k) apply_face(f, bcs.face[f], bdf, qn, qnm1, q);
}

}  // namespace hibmpm
