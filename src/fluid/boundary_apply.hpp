#pragma once
// Applies the per-face boundary conditions (NUMERICS §1.8) to the boundary
// nodes of a state, on the owned nodes and the first ghost layer, so that all
// ranks hold identical boundary values without a second exchange.
#include <array>
#include <memory>

#include "fluid/boundary.hpp"
#include "fluid/physical_time.hpp"
#include "fluid/state.hpp"

namespace hibmpm {

class BoundaryApplier {
 public:
  /// Checks the conditions against the grid (periodic faces where the grid is
  /// periodic and only there) and precomputes inflow profiles; throws InputError.
  BoundaryApplier(const Grid& grid, const Metrics& metrics, const BoundaryConditions& bcs);

  /// Updates the convective-outflow speeds U_c from the level-n state (once per physical step).
  void begin_step(const BoundaryConditions& bcs, const FlowState& level_n);

  /// Sets boundary-node values of q. q's interior ghosts must be exchanged.
  /// bdf.steady(): convective outflows reduce to zero gradient.
  void apply(const BoundaryConditions& bcs, const BdfCoefficients& bdf, const FlowState* level_n,
             const FlowState* level_nm1, FlowState& q) const;

 private:
  void apply_face(int face, const BoundaryCondition& bc, const BdfCoefficients& bdf, const FlowState* qn,
                  const FlowState* qnm1, FlowState& q) const;

  const Grid* grid_;
  const Metrics* metrics_;
  std::array<std::unique_ptr<Field>, 6> profile_;  // parabolic inflow factor per face
  std::array<double, 6> convective_speed_{};
};

}  // namespace hibmpm
