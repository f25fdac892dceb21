#pragma once
// Membranes (capsules) in the flow (paper Section 4 with §3.4's shells, NUMERICS §4): each a
// two-sided immersed body whose vertices are the material points of an MPM membrane. A step
// advances the membrane under the fluid's load (the traction jump sigma_out n - sigma_in n per
// triangle, a third to each vertex), places its new surface and vertex velocities into the IB and
// solves the fluid; explicitly or with sub-iterations on the vertex loads (PartitionedStep).
//
// The fluid inside a closed membrane is incompressible, but the IB sets the membrane's velocity
// and the fluid can only answer with pressure gradients: the pressure level of an enclosed
// region is free (its mass balance is restored separately, fluid/residual.hpp), so nothing in the
// fluid resists a change of the enclosed volume. The level is the Lagrange multiplier of the
// volume: every membrane step solves (secant iterations) for the uniform interior pressure Pi
// that keeps the enclosed volume of the moved surface at its initial value.
#include <vector>

#include "coupling/fsi.hpp"
#include "solid/mpm_solver.hpp"

namespace hibmpm {

/// Where a membrane's vertex loads come from.
enum class MembraneLoad {
  /// The discrete momentum exchange of the IB nodes (ImmersedBodies::balance_vertex_loads): what
  /// the fluid equations put into the layer; its total is the balance force.
  balance,
  /// The probe tractions of both sides (surface_traction), a third of each triangle's to its
  /// vertices: low by the near-wall profile's curvature on coarse grids (docs/fsi.md).
  probes,
};

/// A membrane of the coupling: its MPM shell (reference units) and its index among the bodies.
struct FreeMembrane {
  int ib_index = 0;
  MpmSolver solid;
  double volume = 0.0;  // the enclosed volume at t = 0 (set from the surface if 0)
  /// Inflation: the enclosed volume grows to stretch^3 times its initial value, the stretch
  /// ramped linearly over ramp_time (reference units). The fluid inside is pumped in uniformly
  /// (its region's mass balance, fluid/residual.hpp, takes the growth as a uniform source).
  double stretch = 1.0, ramp_time = 0.0;
  /// The enclosed volume the interior holds at time t.
  double target_volume(double t) const;
};

class MembraneCoupling {
 public:
  MembraneCoupling(ImmersedBodies& ib, std::vector<FreeMembrane> membranes, const CouplingOptions& opt,
                   MembraneLoad load = MembraneLoad::balance);

  /// Places the membranes at their current state (call before the first update of ib).
  void place_membranes();
  /// One coupled physical step of size dt (like RigidBodyCoupling::step).
  CouplingReport step(FluidSolver& solver, double dt);

  int count() const { return static_cast<int>(membranes_.size()); }
  const FreeMembrane& membrane(int k) const { return membranes_.at(k); }
  /// The interior pressure Pi of membrane k's volume constraint at the last step.
  double volume_pressure(int k) const { return pressure_.at(k); }
  /// The pressure jump (inside minus outside) membrane k carries: Pi plus the uniform-pressure
  /// part of the fluid's vertex loads (their least-squares fit p a_v, a_v the vertex area vectors).
  double pressure_jump(int k) const;
  /// Restart support: Pi, point positions and velocities, then the loads of the last two steps.
  std::vector<double> save() const;
  bool restore(const std::vector<double>& data);

 private:
  /// The membranes moved from t to t + dt under the stacked vertex loads w.
  std::vector<FreeMembrane> advance(const std::vector<double>& w, double t, double dt, std::vector<double>& pressure);
  void place(const std::vector<FreeMembrane>& moved, double dt);
  std::vector<double> fluid_loads(const FluidSolver& solver);

  ImmersedBodies& ib_;
  std::vector<FreeMembrane> membranes_, trial_;
  std::vector<double> pressure_, trial_pressure_;
  std::vector<double> load_, previous_;  // stacked vertex loads of the last step and the one before
  MembraneLoad load_source_;
  PartitionedStep step_;
};

}  // namespace hibmpm
