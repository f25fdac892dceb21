#include "fluid/level.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fluid/pseudo_time.hpp"
#include "fluid/residual.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"

namespace hibmpm {

FluidLevel::FluidLevel(const Grid& grid, const Metrics& metrics, const BoundaryConditions& bcs)
    : flags(grid),
      q(grid, ""),
      qn(grid, "n_"),
      qnm1(grid, "nm1_"),
      r(grid, "R_"),
      grid_(&grid),
      metrics_(&metrics),
      bc_(grid, metrics, bcs),
      q0_(grid, "stage0_"),
      rhs_(grid, "irs_rhs_"),
      old_(grid, "irs_old_"),
      dtv_(grid, "dtau_over_volume") {
  for (const BoundaryCondition& f : bcs.face)
    if (f.kind == BoundaryKind::outflow || f.kind == BoundaryKind::convective_outflow) closed_ = false;
  flags_changed(bcs);
}

void FluidLevel::flags_changed(const BoundaryConditions& bcs) {
  closure_.build(flags, bcs);
  ib_faces_.build(*metrics_, flags);
  fluid_volumes_ = closed_ || flags.region_count() > 1 ? fluid_volumes(*metrics_, flags) : std::vector<double>{};
  int any = 0;
  for_each(grid_->owned(), [&](int i, int j, int k) { any |= flags(i, j, k) == NodeKind::ib; });
  MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, grid_->comm());
  has_ib_ = any != 0;
}

void FluidLevel::apply_boundaries(const BoundaryConditions& bcs, const PseudoProblem& pb) {
  q.exchange();
  if (immersed_boundary) {
    immersed_boundary(q);
    q.exchange();
  }
  bc_.apply(bcs, pb.bdf, pb.steady ? nullptr : &qn, pb.steady || !pb.have_nm1 ? nullptr : &qnm1, q);
}

void FluidLevel::set_history_source(const PseudoProblem& pb) {
  if (pb.steady) return;
  if (!history_) history_ = std::make_unique<FlowState>(*grid_, "history_");
  const double a1 = pb.bdf.a1, a2 = pb.bdf.a2;
  const double* __restrict vol = metrics_->volume.data();
  for (int c = 1; c < 4; ++c) {
    double* __restrict h = (*history_)[c].data();
    const double* __restrict xn = qn[c].data();
    const double* __restrict xm = qnm1[c].data();
    for_index_chunks(history_->p.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t o = b; o < e; ++o) h[o] = vol[o] * (a1 * xn[o] + a2 * xm[o]);
    });
  }
}

void FluidLevel::residual(const FluidParams& prm, const PseudoProblem& pb, bool use_stage_start,
                          FlowState& res) const {
  ResidualSources src;
  if (!pb.steady) {
    // NUMERICS §1.6.1 BDF2 physical-time term, momentum only (I_0)
    src.a0 = pb.bdf.a0;
    src.x = use_stage_start && prm.point_implicit ? &q0_ : &q;
  }
  if (forcing) {
    for (int c = 0; c < 4; ++c) src.s[c] = (*forcing)[c].data();
  } else if (history_ && !pb.steady) {
    for (int c = 1; c < 4; ++c) src.s[c] = (*history_)[c].data();
  }
  compute_residual(*metrics_, flags, closure_, prm, q, res, src);
  if (has_ib_ && prm.ib_volume_flux_correction) correct_ib_volume_flux(*metrics_, ib_faces_, prm, q, res);
  if (!fluid_volumes_.empty()) remove_mass_imbalance(*metrics_, flags, fluid_volumes_, !closed_, res);
}

std::array<double, 4> FluidLevel::face_flux(const FluidParams& prm, int l, std::ptrdiff_t o) const {
  return compute_face_flux(*metrics_, closure_, prm, q, l, o);
}

bool FluidLevel::runge_kutta_iteration(const FluidParams& prm, const BoundaryConditions& bcs,
                                       const PseudoProblem& pb, const StageOneCheck& check, double* update) {
  const Grid& g = *grid_;
  const double dt_clip =
      (!pb.steady && !prm.point_implicit) ? 1.0 / pb.bdf.a0 : std::numeric_limits<double>::infinity();
  const double eps_irs = residual_smoothing_epsilon(prm);
  const double* __restrict vol = metrics_->volume.data();
  const double* __restrict fluid = flags.fluid_mask();
  const Box& ob = g.owned();
  // NUMERICS §1.6.4 local pseudo step (frozen over the four stages)
  local_pseudo_time_step(*metrics_, flags, prm, q, dt_clip, dtv_);
  for (int stage = 0; stage < 4; ++stage) {
    // The stage start Q^(0) is q itself at the first stage, whose update loop then stores it
    // in q0_ (no pass of its own for the copy); q0_ is read at owned fluid nodes only.
    residual(prm, pb, stage > 0, r);
    if (stage == 0 && check && check(r)) return false;
    smooth_residual(flags, eps_irs, prm.irs_sweeps, r, rhs_, old_);  // NUMERICS §1.6.5
    // NUMERICS §1.6.2 RK stage, §1.6.3 point-implicit BDF term:
    // (1 + alpha dtau a0) (Q^(k) - Q^(0)) = -alpha dtau / V  Rbar*
    const double alpha = kRungeKuttaAlpha[stage];
    const double a0 = (!pb.steady && prm.point_implicit) ? pb.bdf.a0 : 0.0;
    // Per plane the largest velocity update (order-free, so any thread count gives the same).
    const std::vector<double> plane_update = per_plane<double>(ob, [&](int k) {
      double plane_upd = 0.0;
      for (int j = ob.lo[1]; j < ob.hi[1]; ++j) {
        const std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
        const int n = ob.extent(0);
        const double* __restrict fl = fluid + o;
        const double* __restrict dt = dtv_.data() + o;
        const double* __restrict v = vol + o;
        // The step of each equation: alpha dtau for the pressure, alpha dtau / (1 + alpha dtau a0)
        // for the momentum (the BDF term acts on it only); one division per node, not three.
        thread_local std::vector<double> steps;
        steps.resize(2 * std::size_t(n));
        double* __restrict sp = steps.data();
        double* __restrict sm = sp + n;
#pragma omp simd
        for (int i = 0; i < n; ++i) {
          sp[i] = alpha * dt[i];
          sm[i] = sp[i] / (1.0 + sp[i] * v[i] * a0);
        }
        for (int c = 0; c < 4; ++c) {
          double* __restrict x = q[c].data() + o;
          double* __restrict x0 = q0_[c].data() + o;
          const double* __restrict rc = r[c].data() + o;
          const double* __restrict sc = c == 0 ? sp : sm;
          // The update test covers the velocity. The pressure's update, alpha dtau beta div v, is
          // bounded through div_tol: an absolute bound on it would ask for a divergence beta dtau
          // times smaller than div_tol.
          if (stage == 3 && c > 0) {
            double row_upd = 0.0;
#pragma omp simd reduction(max : row_upd)
            for (int i = 0; i < n; ++i) {
              const double d = fl[i] != 0.0 ? -sc[i] * rc[i] : 0.0;
              x[i] = fl[i] != 0.0 ? x0[i] + d : x[i];
              row_upd = std::max(row_upd, std::fabs(d));
            }
            plane_upd = std::max(plane_upd, row_upd);
          } else if (stage == 0) {
#pragma omp simd
            for (int i = 0; i < n; ++i) {
              const double start = x[i];
              x0[i] = start;
              x[i] = fl[i] != 0.0 ? start - sc[i] * rc[i] : start;
            }
          } else {
#pragma omp simd
            for (int i = 0; i < n; ++i) x[i] = fl[i] != 0.0 ? x0[i] - sc[i] * rc[i] : x[i];
          }
        }
      }
      return plane_upd;
    });
    const double upd = plane_update.empty() ? 0.0 : *std::max_element(plane_update.begin(), plane_update.end());
    if (stage == 3 && update) MPI_Allreduce(&upd, update, 1, MPI_DOUBLE, MPI_MAX, g.comm());
    apply_boundaries(bcs, pb);
  }
  return true;
}

}  // namespace hibmpm
