#pragma once
// Rigid-body option for immersed bodies (NUMERICS §3.6 "the rigid sphere problem"): 6-DOF
// Newton-Euler motion of a surface, driven by the same per-surface-node forces an MPM body takes
// as MaterialPoints::f_ext (traction x area, NUMERICS §2.11 item 6), so that a rigid body need not
// be emulated by a stiff material and its tiny explicit time step.
//
// State: centre of mass x_c, velocity v_c, orientation quaternion q (body -> world), angular
// momentum L about x_c (world frame). L rather than omega is the state so that a torque-free step
// conserves it exactly; omega = R I_b^-1 R^T L.
// One step of size dt with a force F and torque T held fixed over the step:
//   v^{n+1} = v^n + dt F / m,  x^{n+1} = x^n + dt (v^n + v^{n+1}) / 2   (exact for constant F)
//   L^{n+1} = L^n + dt T,      q^{n+1} = exp(dt omega^{n+1/2} / 2) q^n  (implicit midpoint,
//                                                                        fixed-point iterated)
// Motion kinds: free (the above), fixed (never moves), prescribed (v(t), omega(t) given; forces
// are still summed so the caller can report them).
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "solid/material_points.hpp"
#include "solid/surface.hpp"
#include "util/wrench.hpp"

namespace hibmpm {

using Quat = Eigen::Quaterniond;

/// Mass, centre of mass and inertia tensor (about the centre of mass, world axes).
struct MassProperties {
  double mass = 0.0;
  Vec3 centre = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

/// Homogeneous solid enclosed by a closed, outward-oriented surface (signed tetrahedra from the
/// origin; exact for the polyhedron).
MassProperties solid_mass_properties(const SurfaceMesh& surface, double density);
/// Thin shell of areal density rho_s h0 on the triangles (exact for flat triangles).
MassProperties shell_mass_properties(const SurfaceMesh& surface, double areal_density);

/// Resultant force and torque (about `about`) of per-node forces.
Wrench resultant(const std::vector<Vec3>& x, const std::vector<Vec3>& f, const Vec3& about);

enum class RigidBodyMotion { free, fixed, prescribed };

/// What a restart needs of a rigid body.
struct RigidBodyState {
  double time = 0.0;
  Vec3 centre = Vec3::Zero(), velocity = Vec3::Zero(), angular_momentum = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

class RigidBody {
 public:
  /// v(t) and omega(t) of a prescribed motion (world frame, t = time at the end of the step).
  using Prescription = std::function<void(double t, Vec3& v, Vec3& omega)>;

  /// The surface in its initial position; the body frame is the world frame at t = 0.
  RigidBody(const SurfaceMesh& surface, const MassProperties& props, RigidBodyMotion motion = RigidBodyMotion::free);

  void set_velocity(const Vec3& v, const Vec3& omega);
  void set_prescription(Prescription p) { prescription_ = std::move(p); }
  void set_gravity(const Vec3& g) { gravity_ = g; }  ///< body force per unit mass (net weight is the caller's)

  /// One step of size dt under per-surface-node forces f (size = vertex count) plus gravity.
  void step(double dt, const std::vector<Vec3>& node_forces);
  /// One step under a given external wrench about the centre of mass (gravity added).
  void step(double dt, const Wrench& external);

  double time() const { return t_; }
  RigidBodyState state() const { return {t_, xc_, vc_, L_, q_}; }
  void set_state(const RigidBodyState& s) {
    t_ = s.time, xc_ = s.centre, vc_ = s.velocity, L_ = s.angular_momentum, q_ = s.orientation;
  }
  const Vec3& centre() const { return xc_; }
  const Vec3& velocity() const { return vc_; }
  const Quat& orientation() const { return q_; }
  const Vec3& angular_momentum() const { return L_; }  ///< about the centre of mass
  Vec3 angular_velocity() const { return omega_of(q_, L_); }
  Mat3 rotation() const { return q_.toRotationMatrix(); }
  /// World inertia tensor R I_b R^T.
  Mat3 inertia() const;
  double mass() const { return m_; }
  double kinetic_energy() const;
  RigidBodyMotion motion() const { return motion_; }

  /// Current surface node positions x_c + R r_b and velocities v_c + omega x (x - x_c).
  std::vector<Vec3> node_positions() const;
  std::vector<Vec3> node_velocities() const;
  const std::vector<Tri>& triangles() const { return tris_; }

 private:
  Vec3 omega_of(const Quat& q, const Vec3& L) const;
  void rotate(double dt, const Vec3& L_old, const Vec3& L_new);

  std::vector<Vec3> rb_;  // node positions relative to the centre, body frame
  std::vector<Tri> tris_;
  double m_ = 0.0;
  Mat3 Ib_ = Mat3::Identity(), Ib_inv_ = Mat3::Identity();
  RigidBodyMotion motion_;
  Prescription prescription_;
  Vec3 gravity_ = Vec3::Zero();
  double t_ = 0.0;
  Vec3 xc_ = Vec3::Zero(), vc_ = Vec3::Zero(), L_ = Vec3::Zero();
  Quat q_ = Quat::Identity();
};

}  // namespace hibmpm
