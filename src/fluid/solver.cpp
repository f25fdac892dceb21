#include "fluid/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"
#include "util/errors.hpp"

namespace hibmpm {

FluidSolver::FluidSolver(const Grid& grid, const Metrics& metrics, const FluidParams& params,
                         const BoundaryConditions& bcs)
    : grid_(&grid), metrics_(&metrics), params_(params), bcs_(bcs), fine_(grid, metrics, bcs) {
  if (!(params_.reynolds > 0.0) || !(params_.beta > 0.0) || !(params_.cfl > 0.0) || !(params_.vnn > 0.0))
    throw InputError("fluid parameters: reynolds, beta, cfl and vnn must be positive");
  if (params_.multigrid_levels < 1 || params_.multigrid_cycle < 1 || params_.multigrid_cycle > 2)
    throw InputError("fluid parameters: multigrid_levels must be >= 1 and multigrid_cycle 1 (V) or 2 (W)");
  if (params_.multigrid_levels > 1) {
    mg_ = std::make_unique<Multigrid>(grid, bcs_, params_.multigrid_levels);
    if (mg_->level_count() == 1) mg_.reset();
  }
}

void FluidSolver::flags_changed() {
  fine_.flags.exchange();
  fine_.flags_changed(bcs_);
  if (mg_) mg_->restrict_flags(fine_, bcs_, params_.multigrid_freeze_gaps);
}

void FluidSolver::initialize() {
  fine_.apply_boundaries(bcs_, PseudoProblem{});
  fine_.qn.copy_from(fine_.q);
  fine_.qnm1.copy_from(fine_.q);
  have_nm1_ = false;
  dt_prev_ = 0.0;
}

void FluidSolver::restore(const FlowState& q, const FlowState& qn, const FlowState& qnm1, const FluidHistory& h,
                          double time, int step) {
  fine_.q.copy_from(q);
  fine_.qn.copy_from(qn);
  fine_.qnm1.copy_from(qnm1);
  fine_.q.exchange();
  fine_.qn.exchange();
  fine_.qnm1.exchange();
  dt_prev_ = h.dt_prev;
  have_nm1_ = h.have_nm1 && h.dt_prev > 0.0;
  // A coupling sub-iteration restores the history of its step's start: a fallback taken since stays.
  if (h.smoothing_fallback) take_smoothing_fallback(*h.smoothing_fallback);
  time_ = time;
  steps_ = step;
}

void FluidSolver::compute_residual(FlowState& r) {
  const PseudoProblem steady{};
  fine_.apply_boundaries(bcs_, steady);
  fine_.residual(params_, steady, false, r);
}

// NUMERICS §1.7 norms: ||R*_v / V||_inf and ||div v||_inf = ||R_p / (beta V)||_inf
FluidSolver::Norms FluidSolver::residual_norms(const FlowState& r) const {
  const Grid& g = *grid_;
  const double* vol = metrics_->volume.data();
  struct Worst {
    double res = 0.0, div = 0.0;
    Int3 where{0, 0, 0};
    void take(double rv, double dv, const Int3& at) {
      if (rv > res || (rv == res && std::isinf(rv) && where == Int3{0, 0, 0})) {
        res = rv;
        where = at;
      }
      div = std::max(div, dv);
    }
  };
  const Box& ob = g.owned();
  // Per plane, then folded in plane order: the same node is reported whatever the thread count.
  const std::vector<Worst> planes = per_plane<Worst>(ob, [&](int k) {
    Worst w;
    for (int j = ob.lo[1]; j < ob.hi[1]; ++j)
      for (int i = ob.lo[0]; i < ob.hi[0]; ++i) {
        const auto o = g.offset(i, j, k);
        if (!fine_.flags.is_fluid(o)) continue;
        double rv = std::max({std::fabs(r.u.data()[o]), std::fabs(r.v.data()[o]), std::fabs(r.w.data()[o])}) / vol[o];
        double dv = std::fabs(r.p.data()[o]) / (params_.beta * vol[o]);
        if (!std::isfinite(rv) || !std::isfinite(dv)) rv = dv = std::numeric_limits<double>::infinity();
        w.take(rv, dv, {i, j, k});
      }
    return w;
  });
  Worst all;
  for (const Worst& w : planes) all.take(w.res, w.div, w.where);
  const double res = all.res, div = all.div;
  const Int3 where = all.where;
  struct {
    double v;
    int rank;
  } loc{res, mpi_rank(g.comm())}, glob;
  MPI_Allreduce(&loc, &glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, g.comm());
  // The owner sends the node and its position in one message (indices are exact in a double).
  std::array<double, 6> node{double(where[0]), double(where[1]), double(where[2]), 0.0, 0.0, 0.0};
  if (g.owned().contains(where[0], where[1], where[2])) {
    const Vec3 x = g.x(where[0], where[1], where[2]);
    for (int d = 0; d < 3; ++d) node[3 + d] = x[d];
  }
  MPI_Bcast(node.data(), 6, MPI_DOUBLE, glob.rank, g.comm());
  double gdiv = 0.0;
  MPI_Allreduce(&div, &gdiv, 1, MPI_DOUBLE, MPI_MAX, g.comm());
  return {glob.v, gdiv, {int(node[0]), int(node[1]), int(node[2])}, Vec3(node[3], node[4], node[5])};
}

std::string FluidSolver::divergence_message(const Norms& n, double first, int iteration) const {
  const bool bad = !std::isfinite(n.residual) || !std::isfinite(n.divergence);
  const bool blowup = n.residual > params_.blowup_factor * std::max(first, params_.tol_residual_abs);
  if (!bad && !blowup) return {};
  const Vec3& x = n.where_x;
  return fmt::format(
      "fluid solver: {} at physical step {} (t = {:.6g}), pseudo iteration {}: momentum residual {:.3e} "
      "(first {:.3e}), divergence {:.3e}, worst node ({}, {}, {}) at x = ({:.4g}, {:.4g}, {:.4g}). Advice: lower cfl "
      "(now {}) or vnn (now {}), "
      "enable residual_smoothing, raise eps4_continuity/eps4_momentum (now {}/{}), reduce dt, and check the "
      "boundary conditions.",
      bad ? "non-finite residual (NaN/Inf)" : "residual blow-up", steps_ + 1, time_, iteration, n.residual, first,
      n.divergence, n.where[0], n.where[1], n.where[2], x[0], x[1], x[2], params_.cfl, params_.vnn,
      params_.eps4_continuity, params_.eps4_momentum);
}

StepReport FluidSolver::pseudo_iterate(const PseudoProblem& pb, int max_iterations, double relative_drop,
                                       double reference_residual, double tolerance_factor) {
  StepReport rep;
  double update = 0.0;
  int m = 0;
  // NUMERICS §1.7 convergence test on the iterate Q^m, at its first stage
  const FluidLevel::StageOneCheck converged = [&](const FlowState& r) {
    const Norms n = residual_norms(r);
    if (m == 0) rep.residual0 = rep.residual_min = n.residual;
    rep.residual_min = std::min(rep.residual_min, n.residual);
    rep.residual = n.residual;
    rep.divergence = n.divergence;
    rep.update = update;
    rep.pseudo_iterations = m;
    if (const std::string bad = divergence_message(n, rep.residual0, m); !bad.empty()) {
      if (!fallback_armed(pb)) throw NumericalError(bad);
      divergence_ = bad;
      rep.diverged = true;
      return true;
    }
    const double reference = reference_residual > 0.0 ? reference_residual : rep.residual0;
    const bool res_ok = pb.steady
                            ? (n.residual <= relative_drop * rep.residual0 || n.residual < params_.tol_residual_abs)
                            : (n.residual <= tolerance_factor * params_.tol_residual_rel * reference ||
                               n.residual < params_.tol_residual_abs);
    const bool div_ok = n.divergence < tolerance_factor * params_.tol_divergence;
    const bool upd_ok = pb.steady || update < tolerance_factor * params_.tol_update;
    rep.converged = res_ok && div_ok && upd_ok;
    if (observer_)
      observer_({m, n.residual, pb.steady ? rep.residual0 : reference, n.divergence,
                 m == 0 ? std::numeric_limits<double>::quiet_NaN() : update, n.where, n.where_x, rep.converged,
                 tolerance_factor});
    return rep.converged || m >= max_iterations;
  };
  for (;; ++m) {
    if (!pb.steady && interrupt_ && interrupt_()) {
      fine_.q.copy_from(fine_.qn);  // level n untouched until the step completes
      throw StepInterrupted(m);
    }
    if (!fine_.runge_kutta_iteration(params_, bcs_, pb, converged, &update)) return rep;
    if (mg_) mg_->correct(fine_, params_, bcs_, pb, params_.multigrid_cycle);
  }
}

void FluidSolver::take_smoothing_fallback(SmoothingFallback f) {
  fallback_ = std::move(f);
  params_.residual_smoothing = true;
  params_.cfl = params_.smoothing_fallback_cfl;
}

// Unsmoothed pseudo iterations at the four stages' CFL limit cost less per dual-time step than
// smoothed ones where they converge, but the multigrid iteration fails on grids too coarse for a
// body (below about d/h 5, docs/performance.md); smoothing at a higher CFL converges there.
StepReport FluidSolver::iterate_with_smoothing_fallback(const PseudoProblem& pb, double reference_residual,
                                                        double tolerance_factor) {
  if (!step_start_) step_start_ = std::make_unique<FlowState>(*grid_, "step_start_");
  step_start_->copy_from(fine_.q);
  const StepReport first = pseudo_iterate(pb, params_.max_pseudo_iterations, 0.0, reference_residual, tolerance_factor);
  // A solve stopped by the cap while its residual still falls is left as it is (smoothing need
  // not help, and would stay on for the whole run); one whose residual has grown well above its
  // smallest is diverging, below the blow-up threshold.
  constexpr double kDivergingGrowth = 10.0;
  const bool diverging = !first.converged && first.residual > kDivergingGrowth * first.residual_min;
  if (!first.diverged && !diverging) return first;
  take_smoothing_fallback(
      {steps_ + 1, time_, first.pseudo_iterations,
       first.diverged ? divergence_
                      : fmt::format("the momentum residual grew to {:.3e}, {:.0f} times its smallest, in {} pseudo "
                                    "iterations (first {:.3e}, divergence {:.3e})",
                                    first.residual, first.residual / first.residual_min, first.pseudo_iterations,
                                    first.residual0, first.divergence)});
  fine_.q.copy_from(*step_start_);
  step_start_.reset();
  fine_.apply_boundaries(bcs_, pb);
  StepReport rep = pseudo_iterate(pb, params_.max_pseudo_iterations, 0.0, reference_residual, tolerance_factor);
  rep.pseudo_iterations += first.pseudo_iterations;
  return rep;
}

StepReport FluidSolver::step(double dt, double reference_residual, double tolerance_factor) {
  if (!(dt > 0.0)) throw InputError("FluidSolver::step: dt must be positive");
  const PseudoProblem pb{bdf_coefficients(dt, have_nm1_ ? dt_prev_ : 0.0), false, have_nm1_};
  fine_.begin_step(bcs_);
  fine_.set_history_source(pb);
  if (mg_) mg_->begin_step(fine_, bcs_);
  if (params_.extrapolate_guess && have_nm1_) {
    // Second-order initial guess for the pseudo iterations (values of non-fluid nodes are left alone).
    const double w = dt / dt_prev_;
    const std::uint8_t* kind = fine_.flags.data();
    for (int c = 0; c < 4; ++c) {
      double* x = fine_.q[c].data();
      const double* xn = fine_.qn[c].data();
      const double* xm = fine_.qnm1[c].data();
      for (std::size_t o = 0; o < fine_.q[c].size(); ++o)
        if (kind[o] == std::uint8_t(NodeKind::fluid)) x[o] = xn[o] + w * (xn[o] - xm[o]);
    }
  }
  fine_.apply_boundaries(bcs_, pb);
  const StepReport rep =
      fallback_armed(pb) ? iterate_with_smoothing_fallback(pb, reference_residual, tolerance_factor)
                         : pseudo_iterate(pb, params_.max_pseudo_iterations, 0.0, reference_residual, tolerance_factor);
  fine_.qnm1.copy_from(fine_.qn);
  fine_.qn.copy_from(fine_.q);
  have_nm1_ = true;
  dt_prev_ = dt;
  time_ += dt;
  ++steps_;
  return rep;
}

StepReport FluidSolver::solve_steady(int max_iterations, double relative_drop) {
  const PseudoProblem steady{};
  fine_.apply_boundaries(bcs_, steady);
  const StepReport rep = pseudo_iterate(steady, max_iterations, relative_drop);
  fine_.qn.copy_from(fine_.q);
  fine_.qnm1.copy_from(fine_.q);
  have_nm1_ = false;
  dt_prev_ = 0.0;
  return rep;
}

}  // namespace hibmpm
