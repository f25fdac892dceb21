#pragma once
// Sharp-interface reconstruction at the IB nodes (NUMERICS §2.5-2.8; paper §3.4): the velocity
// of every IB node by linear interpolation along the surface normal between the surface point
// x_G (body velocity) and a probe point x_c further out (fluid velocity interpolated
// trilinearly in the host cell of x_c, located in index space), the pressure from the Neumann
// condition of the normal momentum equation dp/dn = -a_body . n, and the rigid-body velocity
// field extended into the solid nodes (§2.9). Surface forces per triangle (§2.11).
//
// Everything is set up once per classification (the probe stencils depend on the flags and the
// IB records only); apply() is cheap and is called after every Runge-Kutta stage through the
// flow solver's immersed-boundary hook. New values are computed from the old state of every
// node first and written afterwards, so the result does not depend on the decomposition.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "fluid/flags.hpp"
#include "fluid/state.hpp"
#include "grid/grid.hpp"
#include "ib/classification.hpp"
#include "ib/spatial_index.hpp"
#include "ib/surface.hpp"

namespace hibmpm {

/// Rigid-body motion: v = U + omega x (x - c), a = A + alpha x (x - c) + omega x (omega x (x - c)).
struct RigidMotion {
  Vec3 velocity{0.0, 0.0, 0.0};
  Vec3 angular_velocity{0.0, 0.0, 0.0};
  Vec3 center{0.0, 0.0, 0.0};
  Vec3 acceleration{0.0, 0.0, 0.0};
  Vec3 angular_acceleration{0.0, 0.0, 0.0};
  Vec3 velocity_at(const Vec3& x) const { return velocity + angular_velocity.cross(x - center); }
  Vec3 acceleration_at(const Vec3& x) const {
    const Vec3 r = x - center;
    return acceleration + angular_acceleration.cross(r) + angular_velocity.cross(angular_velocity.cross(r));
  }
};

/// Velocity (or acceleration) of body `body` at the point x on or near its surface. Any field
/// works (the tests use general linear fields); rigid_fields() builds them from RigidMotion.
using BodyField = std::function<Vec3(int body, const Vec3& x)>;
/// The same at the surface point x of `triangle` with barycentric weights w there: a deforming
/// surface carries its velocity at the vertices (NUMERICS §2.6, u_G = sum w_q v_q).
using SurfaceField = std::function<Vec3(int body, int triangle, const std::array<double, 3>& w, const Vec3& x)>;
struct BodyKinematics {
  BodyField velocity;      // rigid: exact everywhere; deforming: an extension off the surface
  BodyField acceleration;  // empty: zero acceleration (fixed or uniformly moving body), dp/dn = 0
  SurfaceField surface_velocity;      // empty: `velocity` at the point
  SurfaceField surface_acceleration;  // empty: `acceleration` at the point
  /// Velocity of the wall at x, the point of `triangle` with weights w.
  Vec3 wall_velocity(int body, int triangle, const std::array<double, 3>& w, const Vec3& x) const {
    return surface_velocity ? surface_velocity(body, triangle, w, x) : velocity(body, x);
  }
  Vec3 wall_acceleration(int body, int triangle, const std::array<double, 3>& w, const Vec3& x) const {
    if (surface_acceleration) return surface_acceleration(body, triangle, w, x);
    return acceleration ? acceleration(body, x) : Vec3::Zero();
  }
};
BodyKinematics rigid_fields(const std::vector<RigidMotion>& motion);

/// Motion of a deforming surface: the velocity and acceleration of every vertex.
struct VertexMotion {
  std::vector<Vec3> velocity, acceleration;
};
/// Kinematics of bodies of which some deform: body b is rigid (motion[b]) where
/// vertex[b].velocity is empty and deforming otherwise. On a deforming surface the fields are the
/// barycentric combination of the vertex values; off it (solid nodes, probe points, faces of the
/// momentum balance) the least-squares affine fit v = a + G (x - x_c) to the vertex values,
/// exact for rigid and for any linear motion of the surface.
BodyKinematics body_fields(const std::vector<SurfaceMesh>& surfaces, const std::vector<RigidMotion>& motion,
                           const std::vector<VertexMotion>& vertex);

struct ReconstructionOptions {
  /// First probe distance beyond the IB node, d_i = probe_start * h_b (h_b: shortest grid edge
  /// at the node); increased by probe_step * h_b until the host cell has 8 fluid nodes. The host
  /// cell must lie within two index steps of the node (the ghost layers), hence probe_max <= 2.
  double probe_start = 1.0;
  double probe_step = 0.1;
  double probe_max = 2.0;
  /// true: the first probe whose host cell has 8 fluid nodes (the iteration-free rule; the probe
  /// may end up 2 h_b beyond the node). false: the first host cell of fluid and IB nodes, values
  /// converging over the stages (probe nearer the wall, reconstruction within the near-wall region).
  bool require_all_fluid = true;
  /// NUMERICS §2.6: `linear` between x_G and the probe (the paper's rule), or `quadratic`
  /// through x_G and two probes at s_c and 2 s_c - d_b (tangential w = a s + b s^2, normal
  /// w_n = b_n s^2 from continuity at the rigid wall): the IB node may then lie beyond the
  /// linear near-wall region of a boundary layer. `curved`: the quadratic profile in the mapped
  /// distance xi = s / (1 + H' s), H the mean curvature of the wall at x_G as seen from the
  /// node's side. Near a sphere of radius R, xi with H' = H is R (1 - R/r): the Stokes flow past
  /// it is a cubic in xi with small cubic terms (1/4 and 1/2 of the wall slope against 13/4 and
  /// 7/2 of the cubic in s), so the profile's error at the IB node drops about tenfold on coarse
  /// grids. That structure holds within the Oseen distance nu/|w| of the wall, so H' = H / (1 +
  /// Re_p), Re_p = |w_t(s_2)| s_2 / nu the probe's Reynolds number: the quadratic profile in s
  /// where the probes reach beyond it (a boundary layer). Needs set_viscosity().
  enum class Profile { linear, quadratic, curved };
  Profile profile = Profile::linear;
  /// NUMERICS §2.7 with the viscous term of the normal momentum balance it neglects: dp/dn =
  /// -a . n + Re^-1 d2w_n/ds2 at a rigid wall, the second derivative 2 w_n(s_c) / s_c^2 from the
  /// first probe (the secant, not the wall value of the curved profile: along the normal it
  /// follows the decay of dp/dn over the segment the condition spans; in Stokes flow past a
  /// sphere it cuts the IB pressure's error about tenfold). Needs a two-probe profile and
  /// set_viscosity().
  bool viscous_pressure = false;
};
/// "linear", "quadratic" or "curved": the case files' `immersed_boundary.profile` values.
const char* profile_name(ReconstructionOptions::Profile p);

/// Trilinear interpolation stencil of a point in a cell of the ghosted patch.
struct CellStencil {
  std::array<std::ptrdiff_t, 8> offset{};  // local offsets of the 8 cell nodes
  std::array<double, 8> weight{};          // trilinear weights (sum 1; exact for linear fields in x)
  Int3 corner{0, 0, 0};                    // lower corner (global index)
  bool valid = false;
};
/// Locates p in the cells with lower corner within 2 index steps of `near` (ghosted patch
/// only; the reach of the ghost layers) by Newton inversion of the trilinear map; the first
/// cell (nearest first, fixed order) whose local coordinates lie in [0, 1]^3 (tolerance
/// 1e-10). Invalid stencil if none.
CellStencil locate_in_cells(const Grid& g, const Int3& near, const Vec3& p);

struct ReconstructionStats {
  long long ib_nodes = 0;
  long long all_fluid = 0;    // host cell of 8 fluid nodes (the rule)
  long long with_ib = 0;      // no all-fluid host cell within probe_max: fluid/IB/boundary nodes (iterated)
  long long no_stencil = 0;   // not even that: the IB node keeps the surface value (counted, should be 0)
  long long fallback = 0;     // normal projection does not exist (edge/vertex closest point)
  double max_probe_over_h = 0.0;
  long long solid_set = 0;    // solid nodes given a body velocity
  long long linear_only = 0;  // quadratic profile asked, no valid second probe: linear there
};

class IbReconstruction {
 public:
  /// Builds the stencils of the owned IB nodes of a classification (flags exchanged).
  IbReconstruction(const Grid& grid, const NodeFlags& flags, const std::vector<SurfaceMesh>& bodies,
                   const std::vector<IbNode>& ib_nodes, const ReconstructionOptions& opt = {});

  void set_kinematics(const BodyKinematics& k) { kin_ = k; }
  /// 1/Re of the flow, for ReconstructionOptions::viscous_pressure.
  void set_viscosity(double inverse_reynolds) { inverse_reynolds_ = inverse_reynolds; }
  const BodyKinematics& kinematics() const { return kin_; }

  /// Sets the owned IB nodes (p, u, v, w) and the owned solid nodes (velocity = body field)
  /// from q's current values; q must be exchanged. Ghosts are not updated.
  void apply(FlowState& q) const;

  const ReconstructionStats& stats() const { return stats_; }  // global sums (max for the ratio)

  struct Target {
    std::ptrdiff_t node;  // local offset of the IB node
    int body;
    Vec3 x_g, normal;     // surface point and unit direction x_G -> node (NUMERICS §2.5)
    int triangle = -1;    // the triangle of x_G and its barycentric weights there
    std::array<double, 3> weights{};
    double d_b, s_c;      // distances of the node and of the probe from x_G
    CellStencil stencil;
    double s_2 = 0.0;     // quadratic profile: the second probe (invalid stencil: linear)
    CellStencil stencil_2;
    double curvature = 0.0;  // curved profile: the wall's H on the node's side (0: the quadratic profile)
  };
  const std::vector<Target>& targets() const { return targets_; }

 private:
  const Grid& grid_;
  BodyKinematics kin_;
  std::vector<Target> targets_;
  struct SolidNode {
    std::ptrdiff_t node;
    int body;
    Vec3 x;
  };
  std::vector<SolidNode> solids_;
  ReconstructionStats stats_;
  bool viscous_pressure_;
  double inverse_reynolds_ = 0.0;
  mutable std::vector<std::array<double, 4>> buffer_;
};

// ------------------------------------------------------------------ forces ---

struct SurfaceTraction {
  std::vector<Vec3> traction;    // per triangle of the body (t = -p n + Re^-1 dv_t/dn; two-sided: both sides' sum)
  std::vector<double> pressure;  // wall pressure (two-sided: the jump p_out - p_in)
  Vec3 force{0.0, 0.0, 0.0};   // sum t dS
  Vec3 torque{0.0, 0.0, 0.0};  // sum (x_m - center) x t dS
  long long located = 0;       // triangles whose probes were found in the grid (outer side)
  long long located_inside = 0;  // the same on the inner side of a two-sided body
  double probe_distance = 0.0; // d: probe times the longest grid edge near the body
};

/// NUMERICS §2.11 probe method: from each centroid x_m step along n_m to x_m + d n_m and
/// x_m + 2 d n_m (d = probe * local grid spacing, lengthened in steps of 0.2 d up to 1.8 d
/// where the first probe's cell holds a node of the other side), interpolate p and v there trilinearly from
/// fluid/IB nodes, p_m = p_1 + (a . n) d (two-point extrapolation in p is not used: dp/dn is
/// known), dv_t/dn from the second-order one-sided difference [4 (v1 - u) - (v2 - u)] / (2 d),
/// u the body's velocity field, plus the body field's own strain rate (deforming bodies).
/// Triangles are handled by the rank owning the node nearest to the first probe; results are
/// summed over the ranks (every rank returns the same numbers). In a two-sided classification
/// (flags with enclosed regions) every triangle is probed on both sides, each side with the
/// normal into its own fluid, and the tractions are summed: the membrane load
/// sigma_out n - sigma_in n (NUMERICS §2.11 item 7). Collective.
SurfaceTraction surface_traction(const Grid& grid, const NodeFlags& flags, const FlowState& q,
                                 const SurfaceMesh& body, int body_index, const BodyKinematics& kin,
                                 double reynolds, const Vec3& center, double probe = 1.5);

}  // namespace hibmpm
