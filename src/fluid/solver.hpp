#pragma once
// FluidSolver: dual time stepping of the artificial-compressibility equations
// (paper Eq. 1, NUMERICS §1.6): BDF2 in physical time (BDF1 first step),
// four-stage Runge-Kutta in pseudo time with local steps, point-implicit
// physical-time term, JST dissipation, implicit residual smoothing, and the
// per-step convergence test of §1.7.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "fluid/level.hpp"
#include "fluid/multigrid.hpp"

namespace hibmpm {

class Grid;
struct Metrics;

struct StepReport {
  int pseudo_iterations = 0;  // completed pseudo iterations
  double residual = 0.0;      // ||R*_v / V||_inf at the last iterate (momentum)
  double residual0 = 0.0;     // the same at the first iterate
  double residual_min = 0.0;  // the smallest over the iterates
  double divergence = 0.0;    // ||div v||_inf = ||R_p / (beta V)||_inf
  double update = 0.0;        // ||v^{m+1} - v^m||_inf of the last iteration (velocity)
  bool converged = false;
  bool diverged = false;  // stopped at a NaN/Inf or blow-up (only when the smoothing fallback may retry)
};

/// The convergence test of one pseudo iterate (NUMERICS §1.7), as the observer of
/// FluidSolver::set_iteration_observer sees it: the per-iteration history of a solve.
struct PseudoIterationRecord {
  int iteration = 0;        // m: pseudo iterations done in this solve (0: its initial iterate)
  double residual = 0.0;    // ||R*_v / V||_inf (momentum)
  double reference = 0.0;   // what the relative momentum test divides by (the first solve's residual)
  double divergence = 0.0;  // ||div v||_inf
  double update = 0.0;      // ||v^m - v^{m-1}||_inf (NaN at m = 0)
  Int3 worst{0, 0, 0};      // global node of the largest momentum residual
  Vec3 worst_x = Vec3::Zero();
  bool converged = false;  // every test of §1.7 met at this iterate
  double tolerance_factor = 1.0;  // the solve's rel_tol, div_tol and update_tol are this many times looser
};

/// The step at which the unsmoothed pseudo iteration failed and residual smoothing was switched
/// on (FluidParams::smoothing_fallback_cfl).
struct SmoothingFallback {
  int step = 0;               // physical step number (1-based) that was redone
  double start_time = 0.0;    // its start, non-dimensional
  int failed_iterations = 0;  // pseudo iterations of the failed attempt
  std::string reason;
};

/// What a restart needs besides the three state levels.
struct FluidHistory {
  double dt_prev = 0.0;   // size of the last physical step (BDF2 variable-step ratio)
  bool have_nm1 = false;  // level n-1 valid (false: the next step is BDF1)
  std::optional<SmoothingFallback> smoothing_fallback;  // taken: the smoothing is on from then
};

class FluidSolver {
 public:
  FluidSolver(const Grid& grid, const Metrics& metrics, const FluidParams& params, const BoundaryConditions& bcs);

  const Grid& grid() const { return *grid_; }
  const Metrics& metrics() const { return *metrics_; }
  FluidParams& params() { return params_; }
  const FluidParams& params() const { return params_; }
  /// Boundary data may be changed between steps (e.g. a time-dependent wall velocity).
  BoundaryConditions& boundaries() { return bcs_; }

  /// Q = (p, u, v, w) at the current time level (owned values are the truth).
  FlowState& state() { return fine_.q; }
  const FlowState& state() const { return fine_.q; }
  const FlowState& level_n() const { return fine_.qn; }
  const FlowState& level_nm1() const { return fine_.qnm1; }
  /// Multigrid levels in use including the finest (1: single grid).
  int multigrid_levels() const { return mg_ ? mg_->level_count() : 1; }

  /// Node kinds; after changing IB/solid flags call flags_changed().
  NodeFlags& flags() { return fine_.flags; }
  const NodeFlags& flags() const { return fine_.flags; }
  void flags_changed();

  /// Immersed boundaries: `hook` sets the owned IB-node values (and the solid nodes) of an
  /// exchanged state; it runs after every Runge-Kutta stage, before every residual and after
  /// the multigrid correction, like the boundary conditions (FluidLevel::apply_boundaries).
  /// Empty: none. Call flags_changed() after changing the flags.
  using ImmersedBoundaryHook = FluidLevel::ImmersedBoundaryHook;
  void set_immersed_boundary(ImmersedBoundaryHook hook) { fine_.immersed_boundary = std::move(hook); }

  /// Call after setting the initial state: exchanges, applies the BCs, and
  /// makes it the level n of a fresh start (the next step is BDF1).
  void initialize();

  /// One physical step of size dt, pseudo-iterated to convergence (§1.7).
  /// reference_residual > 0: the momentum test is relative to it instead of to this solve's
  /// first residual. A coupling sub-iteration that restarts from the last iterate starts
  /// close to convergence, and a drop relative to its own start would over-solve it.
  /// Throws NumericalError on NaN/Inf or residual blow-up, and StepInterrupted (state back at
  /// level n, nothing else changed) when the interrupt check says so.
  /// With residual smoothing off and params().smoothing_fallback_cfl > 0, the first step that
  /// blows up, or ends unconverged with its residual grown to 10 times its smallest,
  /// is redone from its initial iterate with smoothing at that CFL, which stays on; the report
  /// counts the pseudo iterations of both attempts.
  /// tolerance_factor > 1 loosens the relative-residual, divergence and update tests by that
  /// factor (not the absolute residual test) for this step: a coupling sub-iteration whose load
  /// only sets the next interface guess (PartitionedStep, CouplingOptions::first_solve_tolerance_factor).
  StepReport step(double dt, double reference_residual = 0.0, double tolerance_factor = 1.0);
  /// Set once the smoothing fallback has been taken.
  const std::optional<SmoothingFallback>& smoothing_fallback() const { return fallback_; }

  /// Asked (collectively) before every pseudo iteration of a physical step, so that a stop
  /// request does not wait for a step that may take minutes. Empty: never.
  void set_interrupt_check(std::function<bool()> requested) { interrupt_ = std::move(requested); }

  /// Called collectively (same record on every rank) at every convergence test of every
  /// solve, step() and solve_steady() alike: the pseudo-iteration history. Empty: none.
  using IterationObserver = std::function<void(const PseudoIterationRecord&)>;
  void set_iteration_observer(IterationObserver observer) { observer_ = std::move(observer); }

  /// Pseudo-time iterations of the steady equations (no physical-time term)
  /// until ||R_v/V|| drops by relative_drop (and div < tol_divergence) or
  /// max_iterations. The result becomes level n.
  StepReport solve_steady(int max_iterations, double relative_drop);

  /// Spatial residual R(Q) of the current state (benchmark entry point;
  /// exchanges ghosts and applies the BCs first).
  void compute_residual(FlowState& r);
  /// Flux through the face between the node at offset o and o + e_l of the current state, IB and
  /// solid nodes included (compute_face_flux); the state must be exchanged, as it is after
  /// step() or solve_steady().
  std::array<double, 4> face_flux(int l, std::ptrdiff_t o) const { return fine_.face_flux(params_, l, o); }

  /// Restart support: the history flags, and restoring all three levels.
  FluidHistory history() const { return {dt_prev_, have_nm1_, fallback_}; }
  void restore(const FlowState& q, const FlowState& qn, const FlowState& qnm1, const FluidHistory& h, double time,
               int step);

  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  int step_count() const { return steps_; }

 private:
  struct Norms {
    double residual = 0.0, divergence = 0.0;
    Int3 where{0, 0, 0};
    Vec3 where_x = Vec3::Zero();  // position of `where` (known on every rank)
  };
  StepReport pseudo_iterate(const PseudoProblem& pb, int max_iterations, double relative_drop,
                            double reference_residual = 0.0, double tolerance_factor = 1.0);
  Norms residual_norms(const FlowState& r) const;
  /// Empty if the iterate is finite and has not blown up, else what went wrong.
  std::string divergence_message(const Norms& n, double first, int iteration) const;
  StepReport iterate_with_smoothing_fallback(const PseudoProblem& pb, double reference_residual,
                                             double tolerance_factor);
  /// Records the fallback and switches the smoothing on at its CFL (a fresh one or a restored one).
  void take_smoothing_fallback(SmoothingFallback f);
  bool fallback_armed(const PseudoProblem& pb) const {
    return !pb.steady && !params_.residual_smoothing && params_.smoothing_fallback_cfl > 0.0;
  }

  const Grid* grid_;
  const Metrics* metrics_;
  FluidParams params_;
  BoundaryConditions bcs_;
  FluidLevel fine_;
  std::unique_ptr<Multigrid> mg_;  // null: single grid
  std::function<bool()> interrupt_;
  IterationObserver observer_;
  std::unique_ptr<FlowState> step_start_;  // initial iterate of the step, kept while the fallback is armed
  std::optional<SmoothingFallback> fallback_;
  std::string divergence_;  // what the last diverged attempt stopped at
  double time_ = 0.0, dt_prev_ = 0.0;
  int steps_ = 0;
  bool have_nm1_ = false;
};

}  // namespace hibmpm
