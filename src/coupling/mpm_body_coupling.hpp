#pragma once
// MPM bodies in the flow (paper Section 4, NUMERICS §4): an immersed body whose surface vertices
// are material points of an MPM solid, either
//  - a membrane (capsule, §3.4's shells): two-sided, its vertices are all of its points; or
//  - a volumetric solid (the paper's soft sphere, §5.3): one-sided, its surface vertices the
//    surface material points (add_surface_points) of a body filled with points.
// A step advances the solid under the fluid's vertex loads (membranes: the traction jump
// sigma_out n - sigma_in n), places its new surface and vertex velocities into the IB and solves
// the fluid; explicitly or with sub-iterations on the vertex loads (PartitionedStep).
//
// The fluid inside a closed membrane is incompressible, but the IB sets the membrane's velocity
// and the fluid can only answer with pressure gradients: the pressure level of an enclosed
// region is free (its mass balance is restored separately, fluid/residual.hpp), so nothing in the
// fluid resists a change of the enclosed volume. The level is the Lagrange multiplier of the
// volume: every membrane step solves (secant iterations) for the uniform interior pressure Pi
// that keeps the enclosed volume of the moved surface at its initial value.
#include <functional>
#include <vector>

#include "coupling/fsi.hpp"
#include "coupling/load_ramp.hpp"
#include "solid/mpm_solver.hpp"

namespace hibmpm {

/// Where the vertex loads of an MPM body come from.
enum class MembraneLoad {
  /// The discrete momentum exchange of the IB nodes (ImmersedBodies::balance_vertex_loads): what
  /// the fluid equations put into the layer; its total is the balance force.
  balance,
  /// The probe tractions of both sides (surface_traction), a third of each triangle's to its
  /// vertices: low by the near-wall profile's curvature on coarse grids (docs/fsi.md).
  probes,
};

/// An MPM body of the coupling: its solid (reference units) and its index among the bodies.
struct FreeMpmBody {
  int ib_index = 0;
  MpmSolver solid;
  /// Membranes: the enclosed volume at t = 0 (set from the surface if 0), the target of the
  /// volume constraint.
  double volume = 0.0;
  /// Inflation of a membrane: the enclosed volume grows to stretch^3 times its initial value,
  /// the stretch following `ramp` (reference units). The fluid inside is pumped in uniformly (its
  /// region's mass balance, fluid/residual.hpp, takes the growth as a uniform source).
  double stretch = 1.0;
  LoadRamp ramp{};
  /// Volumetric solids: surface vertex v is material point first_vertex + v, and the surface's
  /// triangles (a membrane's are the solid's own).
  std::size_t first_vertex = 0;
  std::vector<Tri> surface_triangles{};

  /// The enclosed volume a membrane's interior holds at time t.
  double target_volume(double t) const;
  bool is_membrane() const { return solid.is_membrane(); }
  const std::vector<Tri>& triangles() const { return is_membrane() ? solid.triangles() : surface_triangles; }
  std::size_t vertex_count() const { return solid.points().size() - first_vertex; }
  /// The surface the IB sees: the positions of the surface points.
  SurfaceMesh surface() const;
};

class MpmBodyCoupling {
 public:
  MpmBodyCoupling(ImmersedBodies& ib, std::vector<FreeMpmBody> bodies, const CouplingOptions& opt,
                  MembraneLoad load = MembraneLoad::balance);

  /// Places the bodies at their current state (call before the first update of ib).
  void place_bodies();
  /// Body k's points take the velocity u(x) at their positions (an initial condition); call
  /// place_bodies() afterwards.
  void set_velocity(int k, const std::function<Vec3(const Vec3&)>& u);
  /// One coupled physical step of size dt (like RigidBodyCoupling::step).
  CouplingReport step(FluidSolver& solver, double dt);

  int count() const { return static_cast<int>(bodies_.size()); }
  const FreeMpmBody& body(int k) const { return bodies_.at(k); }
  /// The interior pressure Pi of membrane k's volume constraint at the last step (0 for a solid).
  double volume_pressure(int k) const { return pressure_.at(k); }
  /// The pressure jump (inside minus outside) membrane k carries: Pi plus the uniform-pressure
  /// part of the fluid's vertex loads (their least-squares fit p a_v, a_v the vertex area vectors).
  double pressure_jump(int k) const;
  /// Restart support: Pi, the points' positions and velocities (and for volumetric solids their
  /// deformation gradients, stresses and APIC matrices), then the loads of the last two steps.
  std::vector<double> save() const;
  bool restore(const std::vector<double>& data);

 private:
  /// The bodies moved from t to t + dt under the stacked vertex loads w.
  std::vector<FreeMpmBody> advance(const std::vector<double>& w, double t, double dt, std::vector<double>& pressure);
  void place(const std::vector<FreeMpmBody>& moved, double dt);
  std::vector<double> fluid_loads(const FluidSolver& solver);
  /// Floor of the load scale of the strong scheme's test: the membranes' interior pressure loads
  /// and the solids' net weight.
  double load_scale() const;

  ImmersedBodies& ib_;
  std::vector<FreeMpmBody> bodies_, trial_;
  std::vector<double> pressure_, trial_pressure_;
  std::vector<double> load_, previous_;  // stacked vertex loads of the last step and the one before
  MembraneLoad load_source_;
  PartitionedStep step_;
};

}  // namespace hibmpm
