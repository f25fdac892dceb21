#include "fluid/residual.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/dissipation.hpp"
#include "fluid/flags.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"

namespace hibmpm {

Box interior_box(const Grid& g) {
  Box b = g.owned();
  for (int d = 0; d < 3; ++d) {
    if (g.periodic(d)) continue;
    b.lo[d] = std::max(b.lo[d], 1);
    b.hi[d] = std::min(b.hi[d], g.n()[d] - 1);
    if (b.hi[d] < b.lo[d]) b.hi[d] = b.lo[d];
  }
  return b;
}

namespace {

// Fluxes through all faces of direction l that bound an interior node,
// scattered as +F to the node below and -F to the node above the face.
void accumulate_face_fluxes(int l, const Grid& g, const Metrics& m, const DissipationClosure& closure,
                            const FluidParams& prm, const FlowState& q, FlowState& r) {
  const int a = (l + 1) % 3, b = (l + 2) % 3;
  const std::ptrdiff_t s = g.stride(l), sa = g.stride(a), sb = g.stride(b);
  const double* __restrict S0 = m.face_area[l][0].data();
  const double* __restrict S1 = m.face_area[l][1].data();
  const double* __restrict S2 = m.face_area[l][2].data();
  const double* __restrict Gl = m.face_g[l][l].data();
  const double* __restrict Ga = m.face_g[l][a].data();
  const double* __restrict Gb = m.face_g[l][b].data();
  const std::uint8_t* __restrict code = closure.code[l].data();
  const double* __restrict P = q.p.data();
  const double* __restrict U = q.u.data();
  const double* __restrict V = q.v.data();
  const double* __restrict W = q.w.data();
  double* __restrict Rp = r.p.data();
  double* __restrict Ru = r.u.data();
  double* __restrict Rv = r.v.data();
  double* __restrict Rw = r.w.data();
  const double beta = prm.beta, inv_re = 1.0 / prm.reynolds;
  const double e4c = prm.eps4_continuity, e4m = prm.eps4_momentum, e2 = prm.eps2;

  Box fb = interior_box(g);
  if (fb.extent(0) <= 0 || fb.extent(1) <= 0 || fb.extent(2) <= 0) return;
  fb.lo[l] -= 1;
  for (int k = fb.lo[2]; k < fb.hi[2]; ++k)
    for (int j = fb.lo[1]; j < fb.hi[1]; ++j) {
      std::ptrdiff_t o = g.offset(fb.lo[0], j, k);
      for (int i = fb.lo[0]; i < fb.hi[0]; ++i, ++o) {
        const std::ptrdiff_t o1 = o + s;
        // NUMERICS §1.3: face averages and contravariant flux U_f = S_f . v_f
        const double pm = 0.5 * (P[o] + P[o1]);
        const double um = 0.5 * (U[o] + U[o1]), vm = 0.5 * (V[o] + V[o1]), wm = 0.5 * (W[o] + W[o1]);
        const double sx = S0[o], sy = S1[o], sz = S2[o];
        const double uf = sx * um + sy * vm + sz * wm;
        // NUMERICS §1.5.1: spectral radius |U| + sqrt(U^2 + beta |S|^2) at the face
        const double lam = std::fabs(uf) + std::sqrt(uf * uf + beta * (sx * sx + sy * sy + sz * sz));
        const double* c = kDissipationStencil[code[o]];
        auto delta3 = [&](const double* X) { return c[0] * X[o - s] + c[1] * X[o] + c[2] * X[o1] + c[3] * X[o1 + s]; };
        // NUMERICS §1.4: (g^{rl}/J) dv/dxi^r at the face, cross derivatives over 4 nodes
        const double gl = Gl[o], ga = Ga[o], gb = Gb[o];
        auto viscous = [&](const double* X) {
          const double dl = X[o1] - X[o];
          const double da = 0.25 * (X[o + sa] + X[o1 + sa] - X[o - sa] - X[o1 - sa]);
          const double db = 0.25 * (X[o + sb] + X[o1 + sb] - X[o - sb] - X[o1 - sb]);
          return inv_re * (gl * dl + ga * da + gb * db);
        };
        const double dm = e4m * lam;
        // Second-difference dissipation (coarse multigrid levels): -eps2 lambda (X_{p+1} - X_p), off through walls.
        const double d2 = code[o] == 3 ? 0.0 : e2 * lam;
        const double fp = beta * uf + e4c * lam * delta3(P) - d2 * (P[o1] - P[o]);
        const double fu = um * uf + pm * sx - viscous(U) + dm * delta3(U) - d2 * (U[o1] - U[o]);
        const double fv = vm * uf + pm * sy - viscous(V) + dm * delta3(V) - d2 * (V[o1] - V[o]);
        const double fw = wm * uf + pm * sz - viscous(W) + dm * delta3(W) - d2 * (W[o1] - W[o]);
        Rp[o] += fp;
        Ru[o] += fu;
        Rv[o] += fv;
        Rw[o] += fw;
        Rp[o1] -= fp;
        Ru[o1] -= fu;
        Rv[o1] -= fv;
        Rw[o1] -= fw;
      }
    }
}

}  // namespace

void compute_flux_sums(const Metrics& m, const DissipationClosure& closure, const FluidParams& prm, const FlowState& q,
                       FlowState& r) {
  r.fill(0.0);
  for (int l = 0; l < 3; ++l) accumulate_face_fluxes(l, q.p.grid(), m, closure, prm, q, r);
}

// NUMERICS §1.3-1.5: R = sum over faces of (convective + pressure - viscous + dissipation) - V f
void compute_residual(const Metrics& m, const NodeFlags& flags, const DissipationClosure& closure,
                      const FluidParams& prm, const FlowState& q, FlowState& r) {
  const Grid& g = q.p.grid();
  compute_flux_sums(m, closure, prm, q, r);
  // Body force (NUMERICS §1.1 item 5) and the fluid mask (IB, solid, boundary: R = 0).
  const double fx = prm.body_force[0], fy = prm.body_force[1], fz = prm.body_force[2];
  const double* __restrict vol = m.volume.data();
  const std::uint8_t* __restrict kind = flags.data();
  const Box& ob = g.owned();
  for (int k = ob.lo[2]; k < ob.hi[2]; ++k)
    for (int j = ob.lo[1]; j < ob.hi[1]; ++j) {
      std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
      for (int i = ob.lo[0]; i < ob.hi[0]; ++i, ++o) {
        const bool fluid = kind[o] == std::uint8_t(NodeKind::fluid);
        r.p.data()[o] = fluid ? r.p.data()[o] : 0.0;
        r.u.data()[o] = fluid ? r.u.data()[o] - vol[o] * fx : 0.0;
        r.v.data()[o] = fluid ? r.v.data()[o] - vol[o] * fy : 0.0;
        r.w.data()[o] = fluid ? r.w.data()[o] - vol[o] * fz : 0.0;
      }
    }
}

void remove_mass_imbalance(const Metrics& m, const NodeFlags& flags, FlowState& r) {
  const Grid& g = r.p.grid();
  const double* __restrict vol = m.volume.data();
  const std::uint8_t* __restrict kind = flags.data();
  double* __restrict rp = r.p.data();
  const Box& ob = g.owned();
  double local[2] = {0.0, 0.0}, sum[2];
  for_each(ob, [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    if (kind[o] != std::uint8_t(NodeKind::fluid)) return;
    local[0] += rp[o];
    local[1] += vol[o];
  });
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, g.comm());
  if (!(sum[1] > 0.0)) return;
  const double mean = sum[0] / sum[1];
  for_each(ob, [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    if (kind[o] == std::uint8_t(NodeKind::fluid)) rp[o] -= vol[o] * mean;
  });
}

double correct_ib_volume_flux(const Metrics& m, const NodeFlags& flags, const FluidParams& prm, const FlowState& q,
                              FlowState& r) {
  const Grid& g = q.p.grid();
  const std::uint8_t* __restrict kind = flags.data();
  const std::uint8_t ib = std::uint8_t(NodeKind::ib), fluid = std::uint8_t(NodeKind::fluid);
  const double* vel[3] = {q.u.data(), q.v.data(), q.w.data()};
  // The face between nodes a < b along l has its area vector stored at a.
  auto area = [&](int l, std::ptrdiff_t a) {
    const double sx = m.face_area[l][0].data()[a], sy = m.face_area[l][1].data()[a], sz = m.face_area[l][2].data()[a];
    return std::sqrt(sx * sx + sy * sy + sz * sz);
  };
  auto outflow = [&](int l, std::ptrdiff_t a, std::ptrdiff_t b, std::ptrdiff_t from) {
    double uf = 0.0;
    for (int c = 0; c < 3; ++c) uf += m.face_area[l][c].data()[a] * 0.5 * (vel[c][a] + vel[c][b]);
    return from == a ? uf : -uf;
  };
  // Pass 1 sums; pass 2 corrects. Each fluid/IB face belongs to its (owned) fluid node.
  auto for_each_ib_face = [&](auto&& f) {
    for_each(g.owned(), [&](int i, int j, int k) {
      const auto o = g.offset(i, j, k);
      if (kind[o] != fluid) return;
      for (int l = 0; l < 3; ++l) {
        const std::ptrdiff_t s = g.stride(l);
        if (kind[o + s] == ib) f(o, l, o, o + s);
        if (kind[o - s] == ib) f(o, l, o - s, o);
      }
    });
  };
  double local[2] = {0.0, 0.0}, sum[2];
  for_each_ib_face([&](std::ptrdiff_t o, int l, std::ptrdiff_t a, std::ptrdiff_t b) {
    local[0] += outflow(l, a, b, o);
    local[1] += area(l, a);
  });
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, g.comm());
  if (!(sum[1] > 0.0)) return 0.0;
  const double per_area = prm.beta * sum[0] / sum[1];
  double* __restrict rp = r.p.data();
  for_each_ib_face([&](std::ptrdiff_t o, int l, std::ptrdiff_t a, std::ptrdiff_t) { rp[o] -= per_area * area(l, a); });
  return sum[0];
}

}  // namespace hibmpm
