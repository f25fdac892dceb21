#include "fluid/pseudo_time.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "fluid/flags.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"

namespace hibmpm {

namespace {
// Row by row over all owned nodes, selecting the fluid ones at the end (a branch on the node
// kind kept the loop scalar). Rect: node_area[l][m] = 0 for m != l (Metrics::rectilinear),
// terms that add exact zeros and are left out; uniform: node_area[l][l] and the volume are
// constants at the fluid nodes (Metrics::uniform), all interior.
template <MetricKind K>
void local_pseudo_time_step_rows(const Metrics& m, const NodeFlags& flags, const FluidParams& prm, const FlowState& q,
                                 double dt_clip, Field& dtv) {
  const Grid& g = q.p.grid();
  const double beta = prm.beta;
  const double inv_cfl = 1.0 / prm.cfl, inv_vnn_re = 1.0 / (prm.vnn * prm.reynolds);
  constexpr bool Rect = K != MetricKind::general, Uniform = K == MetricKind::uniform;
  const Box& ob = g.owned();
  const int n = ob.extent(0);
  for_each_row(ob, [&](int j, int k) {
    const std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
    const double* __restrict vol = m.volume.data() + o;
    const double* __restrict fl = flags.fluid_mask() + o;
    const double* __restrict U = q.u.data() + o;
    const double* __restrict V = q.v.data() + o;
    const double* __restrict W = q.w.data() + o;
    const double* __restrict A[3][3];
    for (int l = 0; l < 3; ++l)
      for (int c = 0; c < 3; ++c) A[l][c] = m.node_area[l][c].data() + o;
    double* __restrict out = dtv.data() + o;
#pragma omp simd
    for (int i = 0; i < n; ++i) {
      double lam = 0.0, s2 = 0.0;
      for (int l = 0; l < 3; ++l) {
        double un, a2;
        if constexpr (Rect) {
          const double a = Uniform ? m.uniform_area[l] : A[l][l][i];
          un = a * (l == 0 ? U[i] : l == 1 ? V[i] : W[i]);
          a2 = a * a;
        } else {
          const double ax = A[l][0][i], ay = A[l][1][i], az = A[l][2][i];
          un = ax * U[i] + ay * V[i] + az * W[i];
          a2 = ax * ax + ay * ay + az * az;
        }
        lam += std::fabs(un) + std::sqrt(un * un + beta * a2);
        s2 += a2;
      }
      const double v = Uniform ? m.uniform_volume : vol[i];
      const double dtau = std::min(1.0 / (lam * inv_cfl / v + s2 * inv_vnn_re / (v * v)), dt_clip);
      out[i] = fl[i] != 0.0 ? dtau / v : 0.0;
    }
  });
}
}  // namespace

// NUMERICS §1.6.4 local pseudo-time step, dtau / V at the fluid nodes, 0 elsewhere (the ghosts
// keep the 0 they were made with: no loop reads them).
void local_pseudo_time_step(const Metrics& m, const NodeFlags& flags, const FluidParams& prm, const FlowState& q,
                            double dt_clip, Field& dtv) {
  with_metric_kind(
      m, [&](auto kind) { local_pseudo_time_step_rows<decltype(kind)::value>(m, flags, prm, q, dt_clip, dtv); });
}

double residual_smoothing_epsilon(const FluidParams& prm) {
  if (!prm.residual_smoothing) return 0.0;
  const double r = prm.cfl / prm.cfl_star;
  return std::max(0.0, 0.25 * (r * r - 1.0));
}

// NUMERICS §1.6.5 implicit residual smoothing (Jacobi-iterated, IB-masked)
void smooth_residual(const NodeFlags& flags, double eps, int sweeps, FlowState& r, FlowState& rhs, FlowState& old) {
  if (eps <= 0.0 || sweeps <= 0) return;
  const Grid& g = r.p.grid();
  const std::ptrdiff_t s0 = g.stride(0), s1 = g.stride(1), s2 = g.stride(2);
  const double inv_diag = 1.0 / (1.0 + 6.0 * eps);
  const double* __restrict fluid = flags.fluid_mask();
  rhs.copy_from(r);
  const Box& ob = g.owned();
  // The iterate alternates between r and old, so that no sweep copies it.
  FlowState* from = &r;
  FlowState* to = &old;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    from->exchange();  // iterate with valid ghosts; non-fluid nodes hold 0 (residual mask)
    for (int c = 0; c < 4; ++c) {
      const double* __restrict b = rhs[c].data();
      const double* __restrict x0 = (*from)[c].data();
      double* __restrict x = (*to)[c].data();
      for_each_row(ob, [&](int j, int k) {
        std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
        for (int i = ob.lo[0]; i < ob.hi[0]; ++i, ++o) {
          const double nb = x0[o - s0] + x0[o + s0] + x0[o - s1] + x0[o + s1] + x0[o - s2] + x0[o + s2];
          x[o] = fluid[o] != 0.0 ? (b[o] + eps * nb) * inv_diag : 0.0;
        }
      });
    }
    std::swap(from, to);
  }
  if (from != &r) r.copy_from(*from);
}

}  // namespace hibmpm
