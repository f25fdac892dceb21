#pragma once
// Immersed bodies inside a flow solve: the surfaces at the current time, their node
// classification and IB reconstruction, redone before every physical step as the bodies move
// (NUMERICS §2.9: fresh nodes become IB nodes, solid nodes carry the body's velocity field), and
// the surface forces on them (§2.11). The one place where the fluid solver meets the bodies;
// prescribed motion now, the solid's surface later (the coupling passes new surfaces and
// velocity fields in through the same update).
#include <memory>
#include <vector>

#include "fluid/solver.hpp"
#include "ib/classification.hpp"
#include "ib/reconstruction.hpp"

namespace hibmpm {

/// Prescribed rigid motion with constant translational velocity V and angular velocity omega
/// about the moving reference point c(t) = c0 + V t; the orientation turns by |omega| t about
/// omega. A body at rest is the zero motion.
struct PrescribedMotion {
  Vec3 center0 = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  Vec3 center(double t) const { return center0 + velocity * t; }
  Eigen::Matrix3d orientation(double t) const;
  RigidMotion motion(double t) const;
  /// The surface at time t from its placement at t = 0.
  void place(const SurfaceMesh& at_rest, double t, SurfaceMesh& out) const;
  /// Largest speed of a point of `at_rest` (the body CFL number is speed dt / h).
  double max_speed(const SurfaceMesh& at_rest) const;
};

struct ImmersedBodiesOptions {
  ReconstructionOptions reconstruction;
  /// ds0 of the near-node search (ClassifyOptions::search_radius; at least the grid spacing).
  double search_radius = 0.0;
  /// Traction probe distance in local grid spacings (NUMERICS §2.11).
  double traction_probe = 1.5;
};

/// What the last update found (global sums).
struct BodyUpdateStats {
  ClassificationStats classification;
  ReconstructionStats reconstruction;
  double seconds = 0.0;  // wall time of the update (classification + stencils + flags)
};

class ImmersedBodies {
 public:
  /// Bodies given at t = 0 (closed, outward, non-overlapping: validate_surface first).
  ImmersedBodies(const Grid& grid, std::vector<SurfaceMesh> at_rest, std::vector<PrescribedMotion> motion,
                 const ImmersedBodiesOptions& opt = {});
  /// Places the bodies at time t, classifies the grid against them, rebuilds the reconstruction
  /// and installs it as the solver's immersed-boundary hook. Call before the physical step
  /// that ends at t (and once at the start). Collective.
  void update(FluidSolver& solver, double t);
  int count() const { return static_cast<int>(at_rest_.size()); }
  double time() const { return time_; }
  const std::vector<SurfaceMesh>& surfaces() const { return surfaces_; }
  const std::vector<RigidMotion>& motions() const { return motions_; }
  const PrescribedMotion& prescribed(int body) const { return prescribed_.at(body); }
  const IbReconstruction& reconstruction() const { return *recon_; }
  const BodyUpdateStats& stats() const { return stats_; }
  /// Surface tractions on body b from the solver's current state (torque about its centre).
  SurfaceTraction traction(const FluidSolver& solver, int body) const;

 private:
  const Grid& grid_;
  std::vector<SurfaceMesh> at_rest_, surfaces_;
  std::vector<PrescribedMotion> prescribed_;
  std::vector<RigidMotion> motions_;
  ImmersedBodiesOptions opt_;
  IbClassifier classifier_;
  std::shared_ptr<IbReconstruction> recon_;
  BodyUpdateStats stats_;
  double time_ = 0.0;
};

}  // namespace hibmpm
