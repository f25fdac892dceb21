#pragma once
// One grid level of the pseudo-time iteration: the discrete operator of
// paper Eq. (1) on that grid (flags, dissipation closure, boundary
// conditions) and the work arrays of the four-stage Runge-Kutta scheme
// (NUMERICS §1.6). The finest level is the flow solver's own; the multigrid
// hierarchy (multigrid.hpp) adds coarser ones with a FAS forcing term.
#include <functional>
#include <memory>

#include "fluid/boundary.hpp"
#include "fluid/boundary_apply.hpp"
#include "fluid/dissipation.hpp"
#include "fluid/flags.hpp"
#include "fluid/params.hpp"
#include "fluid/physical_time.hpp"
#include "fluid/residual.hpp"
#include "fluid/state.hpp"

namespace hibmpm {

class Grid;
struct Metrics;

/// What the pseudo iteration needs from one physical step: the BDF
/// coefficients and levels n, n-1 (null: steady, or no level n-1 yet).
struct PseudoProblem {
  BdfCoefficients bdf;
  bool steady = true;
  bool have_nm1 = false;
};

class FluidLevel {
 public:
  FluidLevel(const Grid& grid, const Metrics& metrics, const BoundaryConditions& bcs);
  FluidLevel(const FluidLevel&) = delete;
  FluidLevel& operator=(const FluidLevel&) = delete;

  const Grid& grid() const { return *grid_; }
  const Metrics& metrics() const { return *metrics_; }

  /// Rebuilds the dissipation closure after the flags changed (flags exchanged first).
  void flags_changed(const BoundaryConditions& bcs);

  /// Convective-outflow speeds from level n (once per physical step).
  void begin_step(const BoundaryConditions& bcs) { bc_.begin_step(bcs, qn); }

  /// Exchanges q's ghosts, lets the immersed-boundary hook (if any) set the IB and solid
  /// nodes and exchanges again, then applies the boundary conditions to q.
  void apply_boundaries(const BoundaryConditions& bcs, const PseudoProblem& pb);

  /// Sets the owned IB/solid node values of an exchanged state (NUMERICS §2.6-2.9). Only the
  /// finest level has one; coarse multigrid levels keep the injected IB values fixed.
  using ImmersedBoundaryHook = std::function<void(FlowState& q)>;
  ImmersedBoundaryHook immersed_boundary;

  /// The finest level's BDF history V (a1 Q^n + a2 Q^{n-1}) of the physical step pb (nothing
  /// if steady), formed once per fluid solve: qn and qnm1 set first.
  void set_history_source(const PseudoProblem& pb);

  /// R*(Q) = R(Q) + V a0 Q_t + S into r, with Q_t = q0 under the point-implicit treatment
  /// (NUMERICS §1.6.3) and q otherwise, S the BDF history (finest level, set_history_source)
  /// or the FAS forcing P (a coarse level, where P holds the restricted fine history: the coarse
  /// one would cancel in P), and the closed-domain compatibility correction (residual.hpp)
  /// applied last. q must be exchanged, boundaries applied.
  void residual(const FluidParams& prm, const PseudoProblem& pb, bool use_stage_start, FlowState& r) const;
  /// compute_face_flux of the current state with this level's dissipation closure.
  std::array<double, 4> face_flux(const FluidParams& prm, int l, std::ptrdiff_t o) const;

  /// Called with the stage-1 residual of every pseudo iteration; true stops
  /// the iteration before that iteration's update (convergence test).
  using StageOneCheck = std::function<bool(const FlowState& r)>;

  /// One four-stage Runge-Kutta pseudo iteration with local steps and IRS
  /// (NUMERICS §1.6.2-1.6.5). Returns false if `check` stopped it, else true.
  /// `update` receives ||Q^{m+1} - Q^m||_inf (global).
  bool runge_kutta_iteration(const FluidParams& prm, const BoundaryConditions& bcs, const PseudoProblem& pb,
                             const StageOneCheck& check, double* update);

  NodeFlags flags;
  FlowState q, qn, qnm1;
  /// FAS forcing P of a coarse level (null on the finest level).
  std::unique_ptr<FlowState> forcing;
  /// Coarse level: the restricted fine state the correction is measured from.
  std::unique_ptr<FlowState> q_start;
  FlowState r;  // residual of the last evaluation

 private:
  const Grid* grid_;
  const Metrics* metrics_;
  DissipationClosure closure_;
  IbFaceList ib_faces_;
  BoundaryApplier bc_;
  bool has_ib_ = false;  // some node is an IB node: the §2.10 volume-flux correction applies
  bool closed_ = true;  // no face fixes the pressure: the continuity residual needs the compatibility correction
  std::vector<double> fluid_volumes_;  // per region, for that correction (empty: none applies)
  std::unique_ptr<FlowState> history_;  // set_history_source's S
  FlowState q0_, rhs_, old_;
  Field dtv_;
};

}  // namespace hibmpm
