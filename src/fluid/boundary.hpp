#pragma once
// Per-face boundary conditions of the box-shaped index domain (NUMERICS §1.8):
// plain data. Boundary nodes (index 0 or N-1 in a non-periodic direction) are
// not solved; their values are set from the condition after every stage.
#include <array>
#include <string>

#include "grid/index.hpp"

namespace hibmpm {

class Grid;
struct Metrics;
struct FlowState;

/// Face index = 2 * direction + side (side 0 = low end, 1 = high end).
enum class Face : int { i_lo = 0, i_hi = 1, j_lo = 2, j_hi = 3, k_lo = 4, k_hi = 5 };
inline constexpr int face_index(int dir, int side) { return 2 * dir + side; }

enum class BoundaryKind {
  periodic,            // the DMDA wraps the ghosts; the grid must be periodic in that direction
  no_slip,             // v = 0, dp/dn = 0 (p_0 = (4 p_1 - p_2) / 3)
  moving_wall,         // v = U + omega x (x - center), dp/dn = 0
  inflow_uniform,      // v = U, dp/dn = 0
  inflow_parabolic,    // v = U * prod_t 4 s_t (1 - s_t) over the non-periodic transverse directions, dp/dn = 0
  outflow,             // dv/dn = 0 (second-order one-sided), p = p_ref
  convective_outflow,  // dv/dt + U_c dv/dn = 0 (BDF2 in t, upwind in n), p = p_ref
  slip,                // v.n = 0, dv_t/dn = 0, dp/dn = 0 (symmetry / free slip)
};

struct BoundaryCondition {
  BoundaryKind kind = BoundaryKind::no_slip;
  Vec3 velocity{0.0, 0.0, 0.0};          // wall translation, uniform inflow, or parabolic peak velocity
  Vec3 angular_velocity{0.0, 0.0, 0.0};  // moving wall rotation omega (rotating cylinder)
  Vec3 center{0.0, 0.0, 0.0};            // rotation centre
  double pressure = 0.0;                 // p_ref at outflows
  double convective_speed = 0.0;         // U_c of the convective outflow; <= 0: mean outflow normal speed at level n
};

struct BoundaryConditions {
  std::array<BoundaryCondition, 6> face;
  BoundaryCondition& operator[](Face f) { return face[static_cast<int>(f)]; }
  const BoundaryCondition& operator[](Face f) const { return face[static_cast<int>(f)]; }
  /// All six faces of one kind, periodic ones where `periodic` says so.
  static BoundaryConditions all(const std::array<bool, 3>& periodic, BoundaryKind kind);
};

const char* to_string(BoundaryKind kind);

}  // namespace hibmpm
