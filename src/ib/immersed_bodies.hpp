#pragma once
// Immersed bodies inside a flow solve: the surfaces at the current time, their node
// classification and IB reconstruction, redone before every physical step as the bodies move
// (NUMERICS §2.9: fresh nodes become IB nodes, solid nodes carry the body's velocity field), and
// the surface forces on them (§2.11). The one place where the fluid solver meets the bodies;
// prescribed motion now, the solid's surface later (the coupling passes new surfaces and
// velocity fields in through the same update).
#include <functional>
#include <memory>
#include <vector>

#include "fluid/solver.hpp"
#include "ib/classification.hpp"
#include "ib/reconstruction.hpp"
#include "util/wrench.hpp"

namespace hibmpm {

/// Prescribed rigid motion: the reference point moves as c(t) = c0 + int_0^t V, the body turns
/// as dR/dt = [omega]x R, R(0) = I, and a surface point has the velocity V + omega x (x - c).
/// V and omega are constants, or functions of time where `velocity_of_t` / `angular_velocity_of_t`
/// are set. Constants are placed exactly. Functions are integrated from t = 0 over fixed panels
/// of length `panel` (3-point Gauss-Legendre for c, 4th-order Magnus for R) whose end values are
/// cached in order, so the placement at t does not depend on which times were asked before: a
/// resumed run places its bodies bit for bit as the uninterrupted one.
struct PrescribedMotion {
  using Function = std::function<Vec3(double)>;
  Vec3 center0 = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  Function velocity_of_t, angular_velocity_of_t;
  double panel = 0.0;  // quadrature panel of the time functions (> 0 when one is set)

  Vec3 velocity_at(double t) const { return velocity_of_t ? velocity_of_t(t) : velocity; }
  Vec3 angular_velocity_at(double t) const {
    return angular_velocity_of_t ? angular_velocity_of_t(t) : angular_velocity;
  }
  Vec3 center(double t) const;
  Eigen::Matrix3d orientation(double t) const;
  RigidMotion motion(double t) const;
  /// The surface at time t from its placement at t = 0.
  void place(const SurfaceMesh& at_rest, double t, SurfaceMesh& out) const;
  /// Largest speed of a point of `at_rest` over [0, t_end] (time functions sampled at the
  /// panel ends; the body CFL number is speed dt / h).
  double max_speed(const SurfaceMesh& at_rest, double t_end = 0.0) const;

 private:
  struct PanelEnd {
    Vec3 center;
    Eigen::Matrix3d orientation;
  };
  /// c and R at the end of panel k (k = 0: t = 0), extending the cache as needed.
  const PanelEnd& panel_end(std::size_t k) const;
  PanelEnd advance(const PanelEnd& from, double t0, double t1) const;
  mutable std::vector<PanelEnd> cache_;
};

struct ImmersedBodiesOptions {
  ReconstructionOptions reconstruction;
  /// ds0 of the near-node search (ClassifyOptions::search_radius; at least the grid spacing).
  double search_radius = 0.0;
  /// Traction probe distance in local grid spacings (NUMERICS §2.11).
  double traction_probe = 1.5;
  /// NUMERICS §2.4: every body is a two-sided membrane with fluid inside (ClassifyOptions).
  bool two_sided = false;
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
  /// The same for a sub-iteration of the physical step the last update() began (strong FSI
  /// coupling): fresh nodes are judged against the classification before that step.
  void update_again(FluidSolver& solver, double t);
  /// Hands body b's placement to the caller (the FSI coupling integrates its motion): from now
  /// on update() installs `surface` and `motion` for it instead of its prescribed motion.
  void drive(int body, const SurfaceMesh& surface, const RigidMotion& motion);
  /// The same for a deforming body (the membrane solver moves its vertices): `motion` holds the
  /// velocity and acceleration of every vertex of `surface`, which keeps its connectivity.
  void drive(int body, const SurfaceMesh& surface, const VertexMotion& motion);
  bool deforming(int body) const { return !vertex_motion_.at(body).velocity.empty(); }
  int count() const { return static_cast<int>(at_rest_.size()); }
  double time() const { return time_; }
  const std::vector<SurfaceMesh>& surfaces() const { return surfaces_; }
  const std::vector<RigidMotion>& motions() const { return motions_; }
  const VertexMotion& vertex_motion(int body) const { return vertex_motion_.at(body); }
  const PrescribedMotion& prescribed(int body) const { return prescribed_.at(body); }
  const IbReconstruction& reconstruction() const { return *recon_; }
  const BodyUpdateStats& stats() const { return stats_; }
  /// Surface tractions on body b from the solver's current state (torque about its centre).
  SurfaceTraction traction(const FluidSolver& solver, int body) const;
  /// Force and torque (about the body's centre) of the fluid on every body from the discrete
  /// momentum balance (NUMERICS §2.11): the net momentum flux (convective, pressure, viscous,
  /// dissipative) from the fluid nodes into the body's IB and solid nodes, each face's flux at
  /// the face's centre, plus the momentum that set sweeps up as it moves with the body. It is
  /// what the discrete fluid equations exchange with the body and the IB layer, whose values the
  /// reconstruction sets (docs/immersed-boundary.md: why the layer's own momentum is left out).
  /// Costs six face fluxes per IB and solid node. Collective.
  std::vector<Wrench> momentum_wrenches(const FluidSolver& solver) const;
  /// The same momentum exchange of body b per surface vertex: every IB node's net inflow goes to
  /// the vertices of its foot point's triangle with the foot's barycentric weights. Sums to the
  /// force of momentum_wrenches. For a two-sided membrane it is the load sigma_out n - sigma_in n
  /// of the discrete equations (the part of the stress the Laplacian viscous flux leaves out,
  /// mu grad u^T n, has no jump across a membrane). Collective.
  std::vector<Vec3> balance_vertex_loads(const FluidSolver& solver, int b) const;

 private:
  void assign_nodes(const NodeFlags& flags, const std::vector<IbNode>& ib_nodes);
  /// Calls exchange(member, face centre, outward face area S, face velocity, momentum into the set)
  /// for every face of body b's IB and solid nodes (the faces inside the set cancel in sums).
  template <class Exchange>
  void for_each_exchange(const FluidSolver& solver, int b, Exchange&& exchange) const;

  const Grid& grid_;
  std::vector<SurfaceMesh> at_rest_, surfaces_;
  std::vector<PrescribedMotion> prescribed_;
  std::vector<RigidMotion> motions_;         // deforming bodies: centroid and mean velocity of the vertices
  std::vector<VertexMotion> vertex_motion_;  // empty for rigid bodies
  std::vector<bool> driven_;
  ImmersedBodiesOptions opt_;
  IbClassifier classifier_;
  std::shared_ptr<IbReconstruction> recon_;
  BodyUpdateStats stats_;
  double time_ = 0.0;
  // Owned-node offsets of the IB and solid nodes of every body (the balance set).
  std::vector<std::vector<Int3>> members_;
  struct Foot {
    int triangle;  // -1 for a solid node
    std::array<double, 3> weights;
  };
  std::vector<std::vector<Foot>> feet_;  // of the IB members (parallel to members_)
};

}  // namespace hibmpm
