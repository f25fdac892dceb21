#include "fluid/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fluid/pseudo_time.hpp"
#include "fluid/residual.hpp"
#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "util/errors.hpp"

namespace hibmpm {

FluidSolver::FluidSolver(const Grid& grid, const Metrics& metrics, const FluidParams& params,
                         const BoundaryConditions& bcs)
    : grid_(&grid),
      metrics_(&metrics),
      params_(params),
      bcs_(bcs),
      flags_(grid),
      bc_(grid, metrics, bcs),
      q_(grid, ""),
      qn_(grid, "n_"),
      qnm1_(grid, "nm1_"),
      q0_(grid, "stage0_"),
      r_(grid, "R_"),
      rhs_(grid, "irs_rhs_"),
      old_(grid, "irs_old_"),
      dtv_(grid, "dtau_over_volume") {
  if (!(params_.reynolds > 0.0) || !(params_.beta > 0.0) || !(params_.cfl > 0.0) || !(params_.vnn > 0.0))
    throw InputError("fluid parameters: reynolds, beta, cfl and vnn must be positive");
  closure_.build(flags_, bcs_);
}

void FluidSolver::flags_changed() {
  flags_.exchange();
  closure_.build(flags_, bcs_);
}

void FluidSolver::initialize() {
  q_.exchange();
  bc_.apply(bcs_, BdfCoefficients{}, nullptr, nullptr, q_);
  qn_.copy_from(q_);
  qnm1_.copy_from(q_);
  have_nm1_ = false;
  dt_prev_ = 0.0;
}

void FluidSolver::restore(const FlowState& q, const FlowState& qn, const FlowState& qnm1, const FluidHistory& h,
                          double time, int step) {
  q_.copy_from(q);
  qn_.copy_from(qn);
  qnm1_.copy_from(qnm1);
  q_.exchange();
  qn_.exchange();
  qnm1_.exchange();
  dt_prev_ = h.dt_prev;
  have_nm1_ = h.have_nm1 && h.dt_prev > 0.0;
  time_ = time;
  steps_ = step;
}

void FluidSolver::compute_residual(FlowState& r) {
  q_.exchange();
  bc_.apply(bcs_, BdfCoefficients{}, nullptr, nullptr, q_);
  hibmpm::compute_residual(*metrics_, flags_, closure_, params_, q_, r);
}

// NUMERICS §1.6.1 BDF2 physical-time term V (a0 Q + a1 Q^n + a2 Q^{n-1}), momentum only (I_0).
// With the point-implicit treatment (§1.6.3) the a0 part is taken at the stage start Q^(0).
void FluidSolver::add_physical_time_term(const BdfCoefficients& bdf, FlowState& r) const {
  const Grid& g = *grid_;
  const FlowState& x = params_.point_implicit ? q0_ : q_;
  const double* __restrict vol = metrics_->volume.data();
  const std::uint8_t* __restrict kind = flags_.data();
  const Box& ob = g.owned();
  for (int c = 1; c < 4; ++c) {
    double* __restrict rc = r[c].data();
    const double* __restrict xc = x[c].data();
    const double* __restrict xn = qn_[c].data();
    const double* __restrict xm = qnm1_[c].data();
    for (int k = ob.lo[2]; k < ob.hi[2]; ++k)
      for (int j = ob.lo[1]; j < ob.hi[1]; ++j) {
        std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
        for (int i = ob.lo[0]; i < ob.hi[0]; ++i, ++o)
          if (kind[o] == std::uint8_t(NodeKind::fluid))
            rc[o] += vol[o] * (bdf.a0 * xc[o] + bdf.a1 * xn[o] + bdf.a2 * xm[o]);
      }
  }
}

// NUMERICS §1.7 norms: ||R*_v / V||_inf and ||div v||_inf = ||R_p / (beta V)||_inf
FluidSolver::Norms FluidSolver::residual_norms(const FlowState& r) const {
  const Grid& g = *grid_;
  const double* vol = metrics_->volume.data();
  double res = 0.0, div = 0.0;
  Int3 where{0, 0, 0};
  for_each(g.owned(), [&](int i, int j, int k) {
    const auto o = g.offset(i, j, k);
    if (!flags_.is_fluid(o)) return;
    double rv = std::max({std::fabs(r.u.data()[o]), std::fabs(r.v.data()[o]), std::fabs(r.w.data()[o])}) / vol[o];
    double dv = std::fabs(r.p.data()[o]) / (params_.beta * vol[o]);
    if (!std::isfinite(rv) || !std::isfinite(dv)) rv = dv = std::numeric_limits<double>::infinity();
    if (rv > res || (rv == res && std::isinf(rv) && where == Int3{0, 0, 0})) {
      res = rv;
      where = {i, j, k};
    }
    div = std::max(div, dv);
  });
  struct {
    double v;
    int rank;
  } loc{res, mpi_rank(g.comm())}, glob;
  MPI_Allreduce(&loc, &glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, g.comm());
  MPI_Bcast(where.data(), 3, MPI_INT, glob.rank, g.comm());
  double gdiv = 0.0;
  MPI_Allreduce(&div, &gdiv, 1, MPI_DOUBLE, MPI_MAX, g.comm());
  return {glob.v, gdiv, where};
}

void FluidSolver::check_finite(const Norms& n, double first, int iteration) const {
  const bool bad = !std::isfinite(n.residual) || !std::isfinite(n.divergence);
  const bool blowup = n.residual > params_.blowup_factor * std::max(first, params_.tol_residual_abs);
  if (!bad && !blowup) return;
  const Vec3 x = grid_->owned().contains(n.where[0], n.where[1], n.where[2])
                     ? grid_->x(n.where[0], n.where[1], n.where[2])
                     : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  throw NumericalError(fmt::format(
      "fluid solver: {} at physical step {} (t = {:.6g}), pseudo iteration {}: momentum residual {:.3e} "
      "(first {:.3e}), divergence {:.3e}, worst node ({}, {}, {}){}. Advice: lower cfl (now {}) or vnn (now {}), "
      "enable residual_smoothing, raise eps4_continuity/eps4_momentum (now {}/{}), reduce dt, and check the "
      "boundary conditions.",
      bad ? "non-finite residual (NaN/Inf)" : "residual blow-up", steps_ + 1, time_, iteration, n.residual, first,
      n.divergence, n.where[0], n.where[1], n.where[2],
      std::isfinite(x[0]) ? fmt::format(" at x = ({:.4g}, {:.4g}, {:.4g})", x[0], x[1], x[2]) : std::string(),
      params_.cfl, params_.vnn, params_.eps4_continuity, params_.eps4_momentum));
}

StepReport FluidSolver::pseudo_iterate(const BdfCoefficients& bdf, int max_iterations, double relative_drop,
                                       bool steady) {
  const Grid& g = *grid_;
  const double dt_clip = (!steady && !params_.point_implicit) ? 1.0 / bdf.a0 * 1.0 : std::numeric_limits<double>::infinity();
  const double eps_irs = residual_smoothing_epsilon(params_);
  const double* __restrict vol = metrics_->volume.data();
  const std::uint8_t* __restrict kind = flags_.data();
  const Box& ob = g.owned();
  StepReport rep;
  double update = 0.0;
  for (int m = 0;; ++m) {
    // NUMERICS §1.6.4 local pseudo step (frozen over the four stages)
    local_pseudo_time_step(*metrics_, flags_, params_, q_, dt_clip, dtv_);
    q0_.copy_from(q_);
    for (int stage = 0; stage < 4; ++stage) {
      hibmpm::compute_residual(*metrics_, flags_, closure_, params_, q_, r_);
      if (!steady) add_physical_time_term(bdf, r_);
      if (stage == 0) {
        // NUMERICS §1.7 convergence test on the iterate Q^m
        const Norms n = residual_norms(r_);
        if (m == 0) rep.residual0 = n.residual;
        rep.residual = n.residual;
        rep.divergence = n.divergence;
        rep.update = update;
        check_finite(n, rep.residual0, m);
        const bool res_ok = steady ? (n.residual <= relative_drop * rep.residual0 ||
                                      n.residual < params_.tol_residual_abs)
                                   : (n.residual <= params_.tol_residual_rel * rep.residual0 ||
                                      n.residual < params_.tol_residual_abs);
        const bool div_ok = n.divergence < params_.tol_divergence;
        const bool upd_ok = steady || update < params_.tol_update;
        if (res_ok && div_ok && upd_ok) {
          rep.converged = true;
          rep.pseudo_iterations = m;
          return rep;
        }
        if (m >= max_iterations) {
          rep.pseudo_iterations = m;
          return rep;
        }
      }
      smooth_residual(flags_, eps_irs, params_.irs_sweeps, r_, rhs_, old_);  // NUMERICS §1.6.5
      // NUMERICS §1.6.2 RK stage, §1.6.3 point-implicit BDF term:
      // (1 + alpha dtau a0) (Q^(k) - Q^(0)) = -alpha dtau / V  Rbar*
      const double alpha = kRungeKuttaAlpha[stage];
      const double a0 = (!steady && params_.point_implicit) ? bdf.a0 : 0.0;
      double upd = 0.0;
      for (int k = ob.lo[2]; k < ob.hi[2]; ++k)
        for (int j = ob.lo[1]; j < ob.hi[1]; ++j) {
          std::ptrdiff_t o = g.offset(ob.lo[0], j, k);
          for (int i = ob.lo[0]; i < ob.hi[0]; ++i, ++o) {
            if (kind[o] != std::uint8_t(NodeKind::fluid)) continue;
            const double adt = alpha * dtv_.data()[o];
            const double implicit = 1.0 / (1.0 + adt * vol[o] * a0);
            q_.p.data()[o] = q0_.p.data()[o] - adt * r_.p.data()[o];
            for (int c = 1; c < 4; ++c) q_[c].data()[o] = q0_[c].data()[o] - adt * implicit * r_[c].data()[o];
            if (stage == 3)
              for (int c = 0; c < 4; ++c) upd = std::max(upd, std::fabs(q_[c].data()[o] - q0_[c].data()[o]));
          }
        }
      if (stage == 3) MPI_Allreduce(&upd, &update, 1, MPI_DOUBLE, MPI_MAX, g.comm());
      q_.exchange();
      bc_.apply(bcs_, bdf, steady ? nullptr : &qn_, steady || !have_nm1_ ? nullptr : &qnm1_, q_);
    }
  }
}

StepReport FluidSolver::step(double dt) {
  if (!(dt > 0.0)) throw InputError("FluidSolver::step: dt must be positive");
  const BdfCoefficients bdf = bdf_coefficients(dt, have_nm1_ ? dt_prev_ : 0.0);
  bc_.begin_step(bcs_, qn_);
  if (params_.extrapolate_guess && have_nm1_) {
    // Second-order initial guess for the pseudo iterations (values of non-fluid nodes are left alone).
    const double w = dt / dt_prev_;
    const std::uint8_t* kind = flags_.data();
    for (int c = 0; c < 4; ++c) {
      double* x = q_[c].data();
      const double* xn = qn_[c].data();
      const double* xm = qnm1_[c].data();
      for (std::size_t o = 0; o < q_[c].size(); ++o)
        if (kind[o] == std::uint8_t(NodeKind::fluid)) x[o] = xn[o] + w * (xn[o] - xm[o]);
    }
  }
  q_.exchange();
  bc_.apply(bcs_, bdf, &qn_, have_nm1_ ? &qnm1_ : nullptr, q_);
  const StepReport rep = pseudo_iterate(bdf, params_.max_pseudo_iterations, 0.0, false);
  qnm1_.copy_from(qn_);
  qn_.copy_from(q_);
  have_nm1_ = true;
  dt_prev_ = dt;
  time_ += dt;
  ++steps_;
  return rep;
}

StepReport FluidSolver::solve_steady(int max_iterations, double relative_drop) {
  const BdfCoefficients steady{};
  q_.exchange();
  bc_.apply(bcs_, steady, nullptr, nullptr, q_);
  const StepReport rep = pseudo_iterate(steady, max_iterations, relative_drop, true);
  qn_.copy_from(q_);
  qnm1_.copy_from(q_);
  have_nm1_ = false;
  dt_prev_ = 0.0;
  return rep;
}

}  // namespace hibmpm
