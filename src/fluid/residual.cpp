#include "fluid/residual.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "fluid/dissipation.hpp"
#include "fluid/flags.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"

namespace hibmpm {

namespace {

// Read-only inputs of the face-flux kernel.
struct FluxInputs {
  const double* area[3][3];  // S^l_m at faces p + 1/2 e_l
  const double* g[3][3];     // g^{rl}/J at the same faces
  const std::uint8_t* code[3];
  const double* q[4];  // p, u, v, w
  std::ptrdiff_t stride[3];
  double beta, inv_re, e4c, e4m, e2;
  const Metrics* metrics;  // its uniform_* constants when MetricKind::uniform
};

// Face fluxes of n consecutive faces of direction L whose lower nodes start at
// offset o0 (i contiguous), written to f[c][0..n). Rect (MetricKind rectilinear or
// uniform): S^l = S^l_l e_l and g^{rl} = 0 for r != l, the same fluxes with the
// vanishing terms left out; Uniform: S^l_l and g^{ll}/J constants. Open: every face
// has closure code 0 (the full third difference, second difference on), so the
// stencil rows are constants and no per-face lookup is needed.
template <int L, MetricKind K, bool Open>
void face_run(const FluxInputs& in, std::ptrdiff_t o0, int n, double* const f[4], double* const closure[5]) {
  constexpr int A = (L + 1) % 3, B = (L + 2) % 3;
  constexpr bool Rect = K != MetricKind::general, Uniform = K == MetricKind::uniform;
  const double sl_c = in.metrics->uniform_area[L], gl_c = in.metrics->uniform_g[L];
  const std::ptrdiff_t s = in.stride[L], sa = in.stride[A], sb = in.stride[B];
  const double* __restrict P = in.q[0] + o0;
  const double* __restrict X0 = in.q[1] + o0;
  const double* __restrict X1 = in.q[2] + o0;
  const double* __restrict X2 = in.q[3] + o0;
  const double* __restrict S0 = in.area[L][0] + o0;
  const double* __restrict S1 = in.area[L][1] + o0;
  const double* __restrict S2 = in.area[L][2] + o0;
  const double* __restrict Sl = in.area[L][L] + o0;
  const double* __restrict Gl = in.g[L][L] + o0;
  const double* __restrict Ga = in.g[L][A] + o0;
  const double* __restrict Gb = in.g[L][B] + o0;
  // NUMERICS §1.5.2: the closure's stencil rows (kDissipationStencil) and whether the
  // second difference acts, looked up per face before the loop below. A byte in that loop
  // would make GCC choose 64 lanes (one zmm of bytes), and rows shorter than 64 faces would
  // then run the scalar loop.
  double* __restrict c0 = closure[0];
  double* __restrict c1 = closure[1];
  double* __restrict c2 = closure[2];
  double* __restrict c3 = closure[3];
  double* __restrict second = closure[4];
  if constexpr (!Open) {
    const std::uint8_t* __restrict code = in.code[L] + o0;
    for (int i = 0; i < n; ++i) {
      const double* row = kDissipationStencil[code[i]];
      c0[i] = row[0];
      c1[i] = row[1];
      c2[i] = row[2];
      c3[i] = row[3];
      second[i] = code[i] == 3 ? 0.0 : 1.0;  // off through walls
    }
  }
  double* __restrict fp = f[0];
  double* __restrict fu = f[1];
  double* __restrict fv = f[2];
  double* __restrict fw = f[3];
  const double beta = in.beta, inv_re = in.inv_re, e4c = in.e4c, e4m = in.e4m, e2 = in.e2;
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const std::ptrdiff_t i1 = i + s;
    // NUMERICS §1.3: face averages and contravariant flux U_f = S_f . v_f
    const double pm = 0.5 * (P[i] + P[i1]);
    const double vm0 = 0.5 * (X0[i] + X0[i1]), vm1 = 0.5 * (X1[i] + X1[i1]), vm2 = 0.5 * (X2[i] + X2[i1]);
    double uf, s2;
    const double sl = Uniform ? sl_c : Sl[i];
    if constexpr (Rect) {
      uf = sl * (L == 0 ? vm0 : L == 1 ? vm1 : vm2);
      s2 = sl * sl;
    } else {
      uf = S0[i] * vm0 + S1[i] * vm1 + S2[i] * vm2;
      s2 = S0[i] * S0[i] + S1[i] * S1[i] + S2[i] * S2[i];
    }
    // NUMERICS §1.5.1: spectral radius |U| + sqrt(U^2 + beta |S|^2) at the face
    const double lam = std::fabs(uf) + std::sqrt(uf * uf + beta * s2);
    auto delta3 = [&](const double* Y) {
      if constexpr (Open)
        return kDissipationStencil[0][0] * Y[i - s] + kDissipationStencil[0][1] * Y[i] +
               kDissipationStencil[0][2] * Y[i1] + kDissipationStencil[0][3] * Y[i1 + s];
      else
        return c0[i] * Y[i - s] + c1[i] * Y[i] + c2[i] * Y[i1] + c3[i] * Y[i1 + s];
    };
    // NUMERICS §1.4: (g^{rl}/J) dv/dxi^r at the face, cross derivatives over 4 nodes
    auto viscous = [&](const double* Y) {
      double d = (Uniform ? gl_c : Gl[i]) * (Y[i1] - Y[i]);
      if constexpr (!Rect) {
        d += Ga[i] * 0.25 * (Y[i + sa] + Y[i1 + sa] - Y[i - sa] - Y[i1 - sa]);
        d += Gb[i] * 0.25 * (Y[i + sb] + Y[i1 + sb] - Y[i - sb] - Y[i1 - sb]);
      }
      return inv_re * d;
    };
    const double dm = e4m * lam;
    // Second-difference dissipation (coarse multigrid levels): -eps2 lambda (X_{p+1} - X_p), off through walls.
    const double d2 = Open ? e2 * lam : e2 * lam * second[i];
    auto momentum = [&](const double* Y, double vm) {
      return vm * uf - viscous(Y) + dm * delta3(Y) - d2 * (Y[i1] - Y[i]);
    };
    fp[i] = beta * uf + e4c * lam * delta3(P) - d2 * (P[i1] - P[i]);
    double fx = momentum(X0, vm0), fy = momentum(X1, vm1), fz = momentum(X2, vm2);
    if constexpr (Rect) {
      (L == 0 ? fx : L == 1 ? fy : fz) += pm * sl;
    } else {
      fx += pm * S0[i];
      fy += pm * S1[i];
      fz += pm * S2[i];
    }
    fu[i] = fx;
    fv[i] = fy;
    fw[i] = fz;
  }
}

// face_run over the n faces from o0, split into the runs of open faces (code 0, most of
// them) and the runs of closed ones next to walls and bodies.
template <int L, MetricKind K>
void face_fluxes(const FluxInputs& in, std::ptrdiff_t o0, int n, double* const f[4], double* const closure[5]) {
  const std::uint8_t* code = in.code[L] + o0;
  for (int i = 0; i < n;) {
    const bool open = code[i] == 0;
    int end = i + 1;
    while (end < n && (code[end] == 0) == open) ++end;
    double* const run[4] = {f[0] + i, f[1] + i, f[2] + i, f[3] + i};
    if (open)
      face_run<L, K, true>(in, o0 + i, end - i, run, closure);
    else
      face_run<L, K, false>(in, o0 + i, end - i, run, closure);
    i = end;
  }
}

// Face fluxes of a rank's interior nodes, each face evaluated once, all three
// directions fused into one pass that writes R once per node:
//   R_p = sum_l F^l_{p+1/2} - F^l_{p-1/2}   (then forced, sourced and masked).
// The faces below the current row (y) and plane (z) are kept from the previous
// row and plane.
struct FluxWorkspace {
  std::vector<double> store;
  double* x[4];
  double* y[2][4];
  double* z[2][4];  // planes of faces k -/+ 1/2, row j at offset j * n0
  double* closure[5];  // face_fluxes' scratch rows
  double* zeros;       // a row of zeros for the absent terms
  void size(int n0, int n1) {
    const std::size_t nx = std::size_t(n0) + 1, row = std::size_t(n0), plane = row * std::size_t(n1);
    store.resize(4 * (nx + 2 * row + 2 * plane) + 6 * nx);
    double* p = store.data();
    for (int c = 0; c < 4; ++c, p += nx) x[c] = p;
    for (auto& yb : y)
      for (int c = 0; c < 4; ++c, p += row) yb[c] = p;
    for (auto& zb : z)
      for (int c = 0; c < 4; ++c, p += plane) zb[c] = p;
    for (double*& c : closure) {
      c = p;
      p += nx;
    }
    zeros = p;
    std::fill(zeros, zeros + nx, 0.0);
  }
};

template <MetricKind K>
void fused_flux_sums_of_slab(const Grid& g, const FluxInputs& in, const Box& b, int k_first, int k_end,
                             const double* fluid, const double* vol, const double force[3], const ResidualSources& src,
                             FlowState& r) {
  const int n0 = b.extent(0), n1 = b.extent(1);
  thread_local FluxWorkspace w;  // grows to the largest grid, then reused: no allocation per call
  w.size(n0, n1);
  double* zlo[4] = {w.z[0][0], w.z[0][1], w.z[0][2], w.z[0][3]};
  double* zhi[4] = {w.z[1][0], w.z[1][1], w.z[1][2], w.z[1][3]};
  double* R[4] = {r.p.data(), r.u.data(), r.v.data(), r.w.data()};
  for (int j = 0; j < n1; ++j) {
    double* row[4] = {zlo[0] + j * n0, zlo[1] + j * n0, zlo[2] + j * n0, zlo[3] + j * n0};
    face_fluxes<2, K>(in, g.offset(b.lo[0], b.lo[1] + j, k_first - 1), n0, row, w.closure);
  }
  for (int k = k_first; k < k_end; ++k) {
    double* ylo[4] = {w.y[0][0], w.y[0][1], w.y[0][2], w.y[0][3]};
    double* yhi[4] = {w.y[1][0], w.y[1][1], w.y[1][2], w.y[1][3]};
    face_fluxes<1, K>(in, g.offset(b.lo[0], b.lo[1] - 1, k), n0, ylo, w.closure);
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      const std::ptrdiff_t o = g.offset(b.lo[0], j, k);
      const std::ptrdiff_t zr = std::ptrdiff_t(j - b.lo[1]) * n0;
      double* zrow_hi[4] = {zhi[0] + zr, zhi[1] + zr, zhi[2] + zr, zhi[3] + zr};
      face_fluxes<0, K>(in, o - 1, n0 + 1, w.x, w.closure);
      face_fluxes<1, K>(in, o, n0, yhi, w.closure);
      face_fluxes<2, K>(in, o, n0, zrow_hi, w.closure);
      for (int c = 0; c < 4; ++c) {
        const double* __restrict fx = w.x[c];
        const double* __restrict fyl = ylo[c];
        const double* __restrict fyh = yhi[c];
        const double* __restrict fzl = zlo[c] + zr;
        const double* __restrict fzh = zrow_hi[c];
        double* __restrict rc = R[c] + o;
        // Body force (NUMERICS §1.1 item 5), the time term and the source; the fluid mask (IB,
        // solid, boundary: R = 0). Absent terms read a row of zeros, which stays in L1.
        const double* __restrict fl = fluid + o;
        const double* __restrict v = vol + o;
        const double vc = in.metrics->uniform_volume;
        const double fc = c == 0 ? 0.0 : force[c - 1];
        const double a0 = c == 0 ? 0.0 : src.a0;
        const double* __restrict x = c > 0 && src.x ? (*src.x)[c].data() + o : w.zeros;
        const double* __restrict s = src.s[c] ? src.s[c] + o : w.zeros;
#pragma omp simd
        for (int i = 0; i < n0; ++i) {
          const double sum = (fx[i + 1] - fx[i]) + (fyh[i] - fyl[i]) + (fzh[i] - fzl[i]);
          const double vi = K == MetricKind::uniform ? vc : v[i];
          rc[i] = fl[i] != 0.0 ? ((sum - vi * fc) + vi * (a0 * x[i])) + s[i] : 0.0;
        }
      }
      std::swap(ylo, yhi);
    }
    std::swap(zlo, zhi);
  }
}

template <MetricKind K>
void fused_flux_sums(const Grid& g, const FluxInputs& in, const double* fluid, const double* vol, const double force[3],
                     const ResidualSources& src, FlowState& r) {
  const Box b = interior_box(g);
  // Each thread's slab of planes starts with the z-faces below its first plane: one plane of
  // faces evaluated twice per thread boundary.
  for_plane_slabs(b, [&](int k_first, int k_end) {
    fused_flux_sums_of_slab<K>(g, in, b, k_first, k_end, fluid, vol, force, src, r);
  });
}

// R = 0 on the owned nodes outside the interior box (boundary nodes of non-periodic faces),
// row by row, so that the cost is that of the boundary. Node by node: the runs are a node or
// two long on most rows, where a call of std::fill costs more than the stores.
void zero_boundary_nodes(const Grid& g, FlowState& r) {
  const Box& ob = g.owned();
  const Box ib = interior_box(g);
  double* R[4] = {r.p.data(), r.u.data(), r.v.data(), r.w.data()};
  for_each_row(ob, [&](int j, int k) {
    const bool inner_row = j >= ib.lo[1] && j < ib.hi[1] && k >= ib.lo[2] && k < ib.hi[2];
    const std::ptrdiff_t o = g.offset(0, j, k);
    auto zero = [&](int from, int to) {
      for (int c = 0; c < 4; ++c)
        for (int i = from; i < to; ++i) R[c][o + i] = 0.0;
    };
    if (!inner_row) {
      zero(ob.lo[0], ob.hi[0]);
    } else {
      zero(ob.lo[0], ib.lo[0]);
      zero(ib.hi[0], ob.hi[0]);
    }
  });
}

FluxInputs flux_inputs(const Metrics& m, const DissipationClosure& closure, const FluidParams& prm,
                       const FlowState& q) {
  const Grid& g = q.p.grid();
  FluxInputs in{};
  for (int l = 0; l < 3; ++l) {
    for (int c = 0; c < 3; ++c) {
      in.area[l][c] = m.face_area[l][c].data();
      in.g[l][c] = m.face_g[l][c].data();
    }
    in.code[l] = closure.code[l].data();
    in.stride[l] = g.stride(l);
  }
  for (int c = 0; c < 4; ++c) in.q[c] = q[c].data();
  in.beta = prm.beta;
  in.inv_re = 1.0 / prm.reynolds;
  in.e4c = prm.eps4_continuity;
  in.e4m = prm.eps4_momentum;
  in.e2 = prm.eps2;
  in.metrics = &m;
  return in;
}

void flux_sums(const Metrics& m, const DissipationClosure& closure, const FluidParams& prm, const FlowState& q,
               const double* fluid, const ResidualSources& sources, FlowState& r) {
  const Grid& g = q.p.grid();
  const FluxInputs in = flux_inputs(m, closure, prm, q);
  zero_boundary_nodes(g, r);
  const double* vol = m.volume.data();
  with_metric_kind(m, [&](auto kind) {
    fused_flux_sums<decltype(kind)::value>(g, in, fluid, vol, prm.body_force.data(), sources, r);
  });
}

// Any face, the domain's boundary faces too, which Metrics::uniform does not cover: the
// rectilinear kernel at most.
template <int L>
void one_face_flux(const FluxInputs& in, bool rectilinear, std::ptrdiff_t o, double* const f[4],
                   double* const closure[5]) {
  if (rectilinear)
    face_fluxes<L, MetricKind::rectilinear>(in, o, 1, f, closure);
  else
    face_fluxes<L, MetricKind::general>(in, o, 1, f, closure);
}

}  // namespace

std::array<double, 4> compute_face_flux(const Metrics& m, const DissipationClosure& closure, const FluidParams& prm,
                                        const FlowState& q, int l, std::ptrdiff_t o) {
  const FluxInputs in = flux_inputs(m, closure, prm, q);
  double f[4], scratch[5];
  double* const fp[4] = {&f[0], &f[1], &f[2], &f[3]};
  double* const cp[5] = {&scratch[0], &scratch[1], &scratch[2], &scratch[3], &scratch[4]};
  if (l == 0)
    one_face_flux<0>(in, m.rectilinear, o, fp, cp);
  else if (l == 1)
    one_face_flux<1>(in, m.rectilinear, o, fp, cp);
  else
    one_face_flux<2>(in, m.rectilinear, o, fp, cp);
  return {f[0], f[1], f[2], f[3]};
}

// NUMERICS §1.3-1.5: R = sum over faces of (convective + pressure - viscous + dissipation) - V f
void compute_residual(const Metrics& m, const NodeFlags& flags, const DissipationClosure& closure,
                      const FluidParams& prm, const FlowState& q, FlowState& r, const ResidualSources& sources) {
  flux_sums(m, closure, prm, q, flags.fluid_mask(), sources, r);
}

namespace {
// Sum over the owned nodes of all ranks of mask * x, row by row (the mask is 1 on fluid
// nodes, 0 elsewhere). Collective.
double masked_sum(const Grid& g, const double* __restrict mask, const double* __restrict x) {
  const Box& ob = g.owned();
  const int n = ob.extent(0);
  double s = sum_over_rows(ob, [&](int j, int k) {
    // Row pointers, not mask[o + i]: with the mixed-width index GCC vectorized the row with gathers.
    const std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
    const double* __restrict mr = mask + o;
    const double* __restrict xr = x + o;
    double row = 0.0;
#pragma omp simd reduction(+ : row)
    for (int i = 0; i < n; ++i) row += mr[i] * xr[i];
    return row;
  });
  MPI_Allreduce(MPI_IN_PLACE, &s, 1, MPI_DOUBLE, MPI_SUM, g.comm());
  return s;
}

// Per region: the sum over the owned fluid nodes of all ranks of x, formed per plane and
// added in plane order (the same on any thread count, like masked_sum). Collective.
std::vector<double> region_sums(const NodeFlags& flags, const double* __restrict x) {
  const Grid& g = flags.grid();
  const std::size_t regions = std::size_t(flags.region_count());
  const double* __restrict mask = flags.fluid_mask();
  const Box& ob = g.owned();
  const std::vector<std::vector<double>> plane = per_plane<std::vector<double>>(ob, [&](int k) {
    std::vector<double> sum(regions, 0.0);
    for (int j = ob.lo[1]; j < ob.hi[1]; ++j)
      for (int i = ob.lo[0]; i < ob.hi[0]; ++i) {
        const auto o = g.offset(i, j, k);
        sum[flags.region(o)] += mask[o] * x[o];
      }
    return sum;
  });
  std::vector<double> s(regions, 0.0);
  for (const std::vector<double>& p : plane)
    for (std::size_t a = 0; a < regions; ++a) s[a] += p[a];
  MPI_Allreduce(MPI_IN_PLACE, s.data(), int(s.size()), MPI_DOUBLE, MPI_SUM, g.comm());
  return s;
}
}  // namespace

std::vector<double> fluid_volumes(const Metrics& m, const NodeFlags& flags) {
  if (flags.region_count() == 1) return {masked_sum(flags.grid(), flags.fluid_mask(), m.volume.data())};
  return region_sums(flags, m.volume.data());
}

void remove_mass_imbalance(const Metrics& m, const NodeFlags& flags, const std::vector<double>& volumes,
                           bool open_outside, FlowState& r) {
  const Grid& g = r.p.grid();
  const double* __restrict vol = m.volume.data();
  const double* __restrict mask = flags.fluid_mask();
  double* __restrict rp = r.p.data();
  const Box& ob = g.owned();
  if (volumes.size() == 1) {
    if (open_outside || !(volumes[0] > 0.0)) return;
    const double mean = masked_sum(g, mask, rp) / volumes[0];
    const int n = ob.extent(0);
    for_each_row(ob, [&](int j, int k) {
      const std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
      const double* __restrict mr = mask + o;  // row pointers, as in masked_sum
      const double* __restrict vr = vol + o;
      double* __restrict rr = rp + o;
      for (int i = 0; i < n; ++i) rr[i] -= mr[i] * vr[i] * mean;
    });
    return;
  }
  std::vector<double> mean = region_sums(flags, rp);
  for (std::size_t a = 0; a < mean.size(); ++a) mean[a] = volumes[a] > 0.0 ? mean[a] / volumes[a] : 0.0;
  if (open_outside) mean[0] = 0.0;  // an open face fixes the pressure level of region 0
  parallel_for_each(ob, [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    rp[o] -= mask[o] * vol[o] * mean[flags.region(o)];
  });
}

void IbFaceList::build(const Metrics& m, const NodeFlags& flags) {
  faces.clear();
  const Grid& g = flags.grid();
  const std::uint8_t* kind = flags.data();
  const std::uint8_t ib = std::uint8_t(NodeKind::ib), fluid = std::uint8_t(NodeKind::fluid);
  for_each(g.owned(), [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    if (kind[o] != fluid || flags.region(o) != 0) return;  // enclosed regions: remove_mass_imbalance
    for (int l = 0; l < 3; ++l) {
      const std::ptrdiff_t s = g.stride(l);
      auto add = [&](std::ptrdiff_t lower) {
        const double sx = m.face_area[l][0].data()[lower], sy = m.face_area[l][1].data()[lower],
                     sz = m.face_area[l][2].data()[lower];
        faces.push_back({o, lower, lower + s, l, std::sqrt(sx * sx + sy * sy + sz * sz)});
      };
      if (kind[o + s] == ib) add(o);
      if (kind[o - s] == ib) add(o - s);
    }
  });
}

double correct_ib_volume_flux(const Metrics& m, const IbFaceList& list, const FluidParams& prm, const FlowState& q,
                              FlowState& r) {
  const double* vel[3] = {q.u.data(), q.v.data(), q.w.data()};
  double local[2] = {0.0, 0.0}, sum[2];
  for (const IbFaceList::Face& f : list.faces) {
    double uf = 0.0;
    for (int c = 0; c < 3; ++c) uf += m.face_area[f.l][c].data()[f.lower] * 0.5 * (vel[c][f.lower] + vel[c][f.upper]);
    local[0] += f.fluid == f.lower ? uf : -uf;  // outflow of the fluid node
    local[1] += f.area;
  }
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, q.p.grid().comm());
  if (!(sum[1] > 0.0)) return 0.0;
  // Phi is the outflow of the fluid nodes into the IB: a growing body's volume comes out of it.
  const double per_area = prm.beta * (sum[0] + prm.ib_volume_growth) / sum[1];
  double* __restrict rp = r.p.data();
  for (const IbFaceList::Face& f : list.faces) rp[f.fluid] -= per_area * f.area;
  return sum[0];
}

}  // namespace hibmpm
