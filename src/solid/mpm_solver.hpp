#pragma once
// Explicit material point method for one solid body (paper §3.2-3.3, NUMERICS §3).
// One solid step is the paper's steps (1)-(12) as named member functions, in order:
//   (1) map_mass_to_grid           (2) map_momentum_to_grid       (3) compute_internal_force
//   (4) compute_external_force     (5) update_grid_velocity       (6) map_velocity_to_points
//   (7) update_positions           (8) map_displacement_to_grid   (9) incremental_deformation_gradient
//   (10) total_deformation_gradient (11) green_lagrange_strain    (12) update_stress
// Membrane bodies replace (3) by the mesh forces (3a-3d) and skip (8)-(12).
// The solver knows nothing of the fluid: surface loads arrive as MaterialPoints::f_ext.
#include <variant>
#include <vector>

#include "solid/background_grid.hpp"
#include "solid/material_points.hpp"
#include "solid/materials.hpp"
#include "solid/membrane.hpp"

namespace hibmpm {

using VolumeMaterial = std::variant<MooneyRivlin, NeoHookean>;
using MembraneLaw = std::variant<MembraneMooneyRivlin, MembraneNeoHookean>;

/// Grid-to-point velocity transfer of step (6).
enum class Transfer {
  FlipPic,  ///< v_s = alpha FLIP + (1 - alpha) PIC (NUMERICS §3.3 step 6)
  /// Affine PIC (Jiang et al. 2015): v_s = sum S_i v_i^L, B_s = sum S_i v_i^L (x_i - x_s)^T, and
  /// p_i = sum m_s (S_i v_s + B_s grad S_i) (for trilinear S, D_s^-1 S_i (x_i - x_s) = grad S_i
  /// exactly, so no inverse is needed). Conserves angular momentum exactly.
  Apic,
};
/// Discrete membrane force of step (3) for membrane bodies.
enum class MembraneModel {
  Triangles,  ///< constant-strain triangles, any law (NUMERICS §3.4 Resolution B)
  Edges,      ///< the paper's edge tensions with cotangent widths, Mooney-Rivlin only (Resolution A)
};

struct MpmParams {
  double h = 0.1;                 ///< background cell size
  int pad_cells = 2;              ///< cells added around the body's box (§3.2)
  Vec3 grid_anchor = Vec3::Zero();///< grid nodes lie at anchor + h (i, j, k)
  double mass_cutoff = 1e-6;      ///< nodes with m_i <= cutoff * max m_i get v_i = 0 (§3.3 step 2)
  Transfer transfer = Transfer::FlipPic;
  double flip = 0.99;             ///< alpha of the FLIP/PIC blend
  double cfl = 0.2;               ///< C in dt_s = C h / (c + |v|) (§3.6)
  Vec3 gravity = Vec3::Zero();    ///< body force per unit mass b (net weight is the caller's choice)
  double local_damping = 0.0;     ///< dynamic relaxation: f_i -= alpha |f_i| v_i/|v_i| (§3.6); 0 = off
};

class MpmSolver {
 public:
  /// Volumetric body: points (e.g. from fill_volume) of reference density rho0.
  MpmSolver(MaterialPoints points, VolumeMaterial material, double rho0, const MpmParams& params);
  /// Membrane body: the points are the vertices of `reference` (same order), with lumped mass
  /// areal_density * sum(triangle areas)/3 (areal_density = rho_s h0).
  MpmSolver(const SurfaceMesh& reference, MembraneLaw law, double areal_density, MembraneModel model,
            const MpmParams& params);

  /// One explicit solid step of size dt: the paper's steps (1)-(12).
  void step(double dt);
  /// Sub-cycles over dt_fluid: n_sub = ceil(dt_fluid / stable_dt()) steps of dt_fluid / n_sub.
  /// Returns n_sub. f_ext is held fixed over the sub-steps.
  int advance(double dt_fluid);
  /// Explicit limit (§3.6): volumetric C h / max(c_p + |v|); membrane C min(l_min, h) / max(c_m + |v|).
  double stable_dt() const;

  /// Internal overpressure of a closed membrane (follower load p * area vector / 3 per vertex).
  void set_pressure(double p) { pressure_ = p; }
  double pressure() const { return pressure_; }

  MaterialPoints& points() { return pts_; }
  const MaterialPoints& points() const { return pts_; }
  const BackgroundGrid& grid() const { return grid_; }
  const MpmParams& params() const { return prm_; }
  bool is_membrane() const { return membrane_; }
  /// Membrane triangles (the surface connectivity of the points); empty for volumetric bodies.
  const std::vector<Tri>& triangles() const { return tris_; }

  double kinetic_energy() const;
  /// Volumetric: sum V0 W(F); membrane: sum A0 Ws(C) of the triangles (edge model: not available, 0).
  double strain_energy() const;
  Vec3 linear_momentum() const;
  /// Total angular momentum about `about`: sum m_s (x_s - about) x v_s plus, for APIC, the affine
  /// part sum m_s eps : B_s^T (= the grid angular momentum right after step 2).
  Vec3 angular_momentum(const Vec3& about = Vec3::Zero()) const;

 private:
  // The paper's steps, in order.
  void map_mass_to_grid();                      // (1)
  void map_momentum_to_grid();                  // (2)
  void compute_internal_force();                // (3) / (3a-3d)
  void compute_external_force();                // (4)
  void update_grid_velocity(double dt);         // (5)
  void map_velocity_to_points();                // (6)
  void update_positions(double dt);             // (7)
  void map_displacement_to_grid(double dt);     // (8)
  void incremental_deformation_gradient();      // (9)
  void total_deformation_gradient();            // (10)
  void green_lagrange_strain();                 // (11)
  void update_stress();                         // (12)

  MaterialPoints pts_;
  MpmParams prm_;
  BackgroundGrid grid_;
  bool membrane_ = false;
  // volumetric body
  VolumeMaterial material_;
  double rho0_ = 1.0;
  // membrane body
  MembraneLaw mlaw_;
  MembraneModel mmodel_ = MembraneModel::Triangles;
  double areal_density_ = 0.0;
  std::vector<Tri> tris_;
  TriangleMembrane tri_membrane_;
  EdgeMembrane edge_membrane_;
  double pressure_ = 0.0;
  // per-step scratch (per point)
  std::vector<Stencil> st_;      // shape functions at x^n, from step (1)
  std::vector<Vec3> vpic_;       // sum_i v_i^L S_i(x^n), from step (6)
  std::vector<Vec3> fpt_;        // per-point force (membrane internal / pressure)
  std::vector<Mat3> dF_;         // Delta F of step (9)
};

}  // namespace hibmpm
