#pragma once
// Fluid-structure coupling of the physical step (paper Section 4, NUMERICS §4): the fluid is
// solved with the immersed boundaries where the solid puts them, the fluid's force goes to the
// solid, the solid's new surface and velocity become the boundary of the next fluid solve.
// Two schemes:
//  - explicit (the paper's sequence, a conventional serial staggered scheme): one pass per step;
//    the solid advances under the force of the previous fluid solve. Cheap, but with a lagged
//    force the added mass m_a of the fluid feeds back with the factor -m_a / m: it diverges
//    when m_a > m (light bodies; a sphere has m_a = rho_f V / 2, so rho_s / rho_f < 1/2) and
//    rings when m_a approaches m.
//  - strong: fixed-point sub-iterations of the whole step (solid, IB, fluid) on the interface
//    force, with Aitken's dynamic relaxation (Irons & Tuck 1969; Kuettler & Wall 2008), until
//    the force changes by less than a tolerance. Stable at any density ratio the fixed point
//    has a solution for; every sub-iteration restarts the fluid step from level n.
// Now: rigid bodies (6-DOF, solid/rigid_body.hpp) driven by the force of the discrete momentum
// balance and the torque of the surface tractions (NUMERICS §2.11), with their net weight
// (m - rho_f V) g, the fluid solving for the dynamic pressure.
#include <functional>
#include <memory>
#include <vector>

#include "coupling/interface_quasi_newton.hpp"
#include "fluid/solver.hpp"
#include "ib/immersed_bodies.hpp"
#include "solid/rigid_body.hpp"

namespace hibmpm {

enum class CouplingScheme { explicit_staggered, strong };

struct CouplingOptions {
  CouplingScheme scheme = CouplingScheme::strong;
  /// Converged when |W^{k+1} - W^k| <= tolerance * max(|W^{k+1}|, |net weight|), W the
  /// stacked force and torque / size of every free body.
  double tolerance = 1e-3;
  int max_iterations = 30;
  double initial_relaxation = 0.5;  // omega_0 of Aitken's sequence, every step
  bool aitken = true;               // false: the constant factor initial_relaxation
  /// Aitken: a step starts from the first factor of the last step that computed one (initial_relaxation at first).
  bool reuse_relaxation = false;
  /// A sub-iteration after the first whose fluid solve needs no pseudo iteration (the fluid
  /// already meets its tests for the new interface) ends the step: the load then changes only
  /// through the IB values, not the fluid's response, and further sub-iterations re-evaluate
  /// the same fluid state (CouplingReport::fluid_limited).
  bool fluid_limited = false;
  /// IQN-ILS (coupling/interface_quasi_newton.hpp) instead of Aitken after the first relaxed
  /// sub-iteration.
  bool quasi_newton = false;
  /// First guess of a step's wrench: 2 W^n - W^{n-1} (true) or W^n.
  bool predictor = true;
  /// A step's first fluid solve ends at per-step tests this many times looser (FluidSolver::step):
  /// its load only sets the first relaxed update, and the later solves continue from its iterate
  /// to the full tests. A step is never ended on a loosened solve.
  double first_solve_tolerance_factor = 1.0;
};

/// Aitken's Delta^2 relaxation of a vector fixed point x = G(x): x^{k+1} = x^k + omega_k r^k,
/// r^k = G(x^k) - x^k, omega_k = -omega_{k-1} r^{k-1}.(r^k - r^{k-1}) / |r^k - r^{k-1}|^2.
class AitkenRelaxation {
 public:
  explicit AitkenRelaxation(double omega0 = 0.5, bool dynamic = true)
      : omega0_(omega0), omega_(omega0), carried_(omega0), dynamic_(dynamic) {}
  /// A new sequence from omega_0, or (keep_factor) from carried().
  void restart(bool keep_factor = false) {
    previous_.clear();
    updates_ = 0;
    omega_ = keep_factor ? carried_ : omega0_;
  }
  double current() const { return omega_; }
  /// What a kept sequence starts from: the first dynamic factor of the last sequence that had
  /// one, computed from its two largest residuals. For a linear map it is the optimal
  /// 1 / (1 - slope); the later factors come from residuals near the evaluations' own noise
  /// (an inexact fluid solve) and scatter. omega_0 until then.
  double carried() const { return carried_; }
  /// Restart support: the factor a continued run's next kept sequence starts from; one that is
  /// no relaxation (outside (0, 2)) is replaced by omega_0.
  void set_carried(double omega) { carried_ = usable(omega) ? omega : omega0_; }
  /// The relaxation factor for residual r (updates the sequence).
  double factor(const std::vector<double>& r);

 private:
  static bool usable(double omega) { return omega > 0.0 && omega < 2.0; }
  double omega0_, omega_, carried_;
  bool dynamic_;
  int updates_ = 0;  // factors handed out in this sequence
  std::vector<double> previous_;
};

struct CouplingSubIteration {
  int pseudo_iterations = 0;    // of its fluid solve
  double residual_rel = 0.0;    // that solve's last momentum residual over the step's first
  double interface_change = 0;  // |G(W^k) - W^k| / scale, what the convergence test bounds
  double relaxation = 0.0;      // Aitken's factor applied after it (0: the step ended, or IQN-ILS)
};

struct CouplingReport {
  int iterations = 0;           // fluid solves this step
  double interface_change = 0;  // last |W^{k+1} - W^k| / scale (0 for the explicit scheme)
  bool converged = true;
  bool fluid_limited = false;   // ended by CouplingOptions::fluid_limited above the tolerance
  StepReport fluid;             // of the last fluid solve
  int pseudo_iterations = 0;    // over every fluid solve of the step
  std::vector<CouplingSubIteration> sub_iterations;  // strong scheme: one per fluid solve
};

/// One coupled physical step on the stacked interface load W of any structure (rigid bodies'
/// wrenches, membranes' vertex forces): explicit, or fixed-point sub-iterations with Aitken's
/// relaxation or IQN-ILS on W, every one restarting the fluid step from level n.
class PartitionedStep {
 public:
  explicit PartitionedStep(const CouplingOptions& opt);
  ~PartitionedStep();

  struct Structure {
    /// Moves the structure from its level n over dt under the load w and places it into the IB.
    std::function<void(const std::vector<double>& w, double dt)> trial;
    /// The load of the fluid's current state on the structure, stacked like w.
    std::function<std::vector<double>(const FluidSolver& solver)> load;
    /// Floor of the load scale of the convergence test (rigid bodies: the net weight), after a load.
    std::function<double()> scale;
  };
  /// w_n: the load the last step ended with; w_nm1: the one before (empty at first). Leaves the
  /// fluid at t + dt and the structure at its last trial, which the caller keeps.
  CouplingReport run(FluidSolver& solver, ImmersedBodies& ib, double dt, const std::vector<double>& w_n,
                     const std::vector<double>& w_nm1, const Structure& s);
  const CouplingOptions& options() const { return opt_; }
  /// The Aitken factor coupling.reuse_relaxation starts the next step from, for checkpoints.
  double relaxation() const { return aitken_.carried(); }
  void set_relaxation(double omega) { aitken_.set_carried(omega); }

 private:
  struct SavedLevels;  // the fluid's levels n and n-1 and the last iterate (strong scheme)
  CouplingOptions opt_;
  AitkenRelaxation aitken_;
  InterfaceQuasiNewton quasi_newton_;
  std::unique_ptr<SavedLevels> saved_;  // allocated at the first strong step
};

/// A rigid body of the coupling: its dynamics and its index among the immersed bodies.
struct FreeRigidBody {
  int ib_index = 0;
  RigidBody body;
  double fluid_mass = 0.0;  // rho_f times its volume: the buoyancy
  double size = 1.0;        // length that makes torque / size a force (the Aitken vector)
};

/// Drives the free bodies of `ib` in reference units (fluid density 1).
class RigidBodyCoupling {
 public:
  RigidBodyCoupling(ImmersedBodies& ib, std::vector<FreeRigidBody> bodies, const Vec3& gravity,
                    const CouplingOptions& opt);
  ~RigidBodyCoupling();

  /// Places the free bodies at their current state (call before the first update of ib).
  void place_bodies();
  /// One coupled physical step of size dt: leaves the fluid at t + dt, the bodies at t + dt and
  /// the IB classified for their new position. Throws NumericalError if the fluid blows up, and
  /// StepInterrupted with fluid and bodies back at level n if a stop request ends the step.
  CouplingReport step(FluidSolver& solver, double dt);

  int count() const { return static_cast<int>(bodies_.size()); }
  const FreeRigidBody& body(int k) const { return bodies_.at(k); }
  /// Hydrodynamic force and torque (about the centre of mass) on free body k from the last
  /// fluid solve.
  const Wrench& hydrodynamic(int k) const { return wrench_.at(k); }
  /// Restart support: body states, the wrenches of the last two steps and the carried Aitken
  /// factor, stacked.
  std::vector<double> save() const;
  /// Restores what save() wrote (or an older checkpoint without the wrench before the last or
  /// without the factor) and places the bodies; false if `data` does not fit.
  bool restore(const std::vector<double>& data);

 private:
  /// The rigid step from level n under the wrenches W (stacked), placed into the IB.
  std::vector<RigidBody> advance(const std::vector<double>& w, double dt) const;
  void place(const std::vector<RigidBody>& moved, double dt);
  std::vector<double> fluid_wrenches(const FluidSolver& solver);
  std::vector<double> stacked(const std::vector<Wrench>& w) const;
  double weight_scale() const;

  ImmersedBodies& ib_;
  std::vector<FreeRigidBody> bodies_;
  std::vector<RigidBody> trial_;  // the bodies at the last trial of the step
  std::vector<Wrench> wrench_;
  std::vector<double> previous_;  // stacked wrench of the step before (predictor), empty at first
  Vec3 gravity_;
  PartitionedStep step_;
};

/// Net weight per unit body mass: a body of density ratio rho_s / rho_f = ratio in gravity g
/// feels (m - rho_f V) g = m (1 - 1 / ratio) g.
inline Vec3 net_gravity(const Vec3& g, double density_ratio) {
  return (1.0 - 1.0 / density_ratio) * g;
}

}  // namespace hibmpm
