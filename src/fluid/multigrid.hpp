#pragma once
// Full-approximation-storage (FAS) multigrid in pseudo time (Jameson 1983,
// "Solution of the Euler equations for two dimensional transonic flow by a
// multigrid method"; NUMERICS §1.6 allows any pseudo-time scheme that keeps
// the converged solution). Coarse levels take every other node of the finer
// one; each level runs the same four-stage Runge-Kutta iteration on its own
// metrics, driven by the forcing
//   P_c = I_f^c R*_f(Q_f) - R*_c(I Q_f),
// so that the coarse problem R*_c(Q_c) + P_c = 0 has the fine solution's
// injection as its solution once the fine residual vanishes: the converged
// answer is the single-grid one, multigrid changes only the speed.
// Transfers: injection of the state, full weighting (27 nodes, weights
// 1, 1/2, 1/4, 1/8: the coarse dual cell is the weighted union of the fine
// ones) of the volume-integrated residual, trilinear prolongation (in index
// space) of the correction Q_c - I Q_f. Coarse nodes live on the rank that
// owns the coincident fine node, so transfers need only the usual halo.
#include <memory>
#include <vector>

#include "fluid/level.hpp"

namespace hibmpm {

class Multigrid {
 public:
  /// Builds up to max_levels - 1 coarse levels below `fine` (fewer if a
  /// direction cannot be halved: non-periodic node counts must be odd,
  /// periodic ones even, at least 5 resp. 4 nodes and 2 per rank remain).
  Multigrid(const Grid& fine, const BoundaryConditions& bcs, int max_levels);
  ~Multigrid();

  /// Levels including the finest.
  int level_count() const { return int(coarse_.size()) + 1; }
  /// Node counts of the coarse levels, finest first.
  std::vector<Int3> coarse_sizes() const;

  /// Copies the finest level's node kinds down (injection), after they changed; freeze_gaps:
  /// freeze_pinched_nodes on every coarse level.
  void restrict_flags(const FluidLevel& fine, const BoundaryConditions& bcs, bool freeze_gaps);
  /// Injects levels n and n-1 at the start of a physical step.
  void begin_step(const FluidLevel& fine, const BoundaryConditions& bcs);
  /// One coarse-grid correction cycle (V: cycle_index 1, W: 2) of the fine
  /// state, which must be exchanged with its boundary conditions applied.
  void correct(FluidLevel& fine, const FluidParams& prm, const BoundaryConditions& bcs, const PseudoProblem& pb,
               int cycle_index);

 private:
  struct Coarse;
  /// Pseudo iterations of the coarsest level per visit: prm.multigrid_coarsest_iterations, or
  /// for 0 (auto) auto_coarsest_iterations with this hierarchy's coarsest level.
  int coarsest_iterations(const FluidParams& prm, const PseudoProblem& pb) const;
  void visit(std::size_t l, FluidLevel& finer, const FluidParams& prm, const BoundaryConditions& bcs,
             const PseudoProblem& pb, int cycle_index);
  std::vector<std::unique_ptr<Coarse>> coarse_;
  double coarsest_spacing_ = 0.0;  // largest cube root of a node volume there, all ranks
  int coarsest_cells_ = 0;         // most cells across it in one direction
};

/// The coarsest level's share of a dual-time step (docs/theory.md §7a): where even its own grid
/// scale is overdamped, rho = sqrt(beta) / (a0 H) < 1/(2 pi) (a0 the BDF coefficient, H its
/// spacing), the pressure relaxes there like a diffusion of number about cfl rho / 3 per
/// iteration, and its smoothest mode, N cells across, needs N^2 / (pi^2 cfl rho) iterations
/// (at most 50). Otherwise (acoustic regime, steady problems, a0 = 0) one.
int auto_coarsest_iterations(double beta, double a0, double spacing, int cells, double cfl);

/// Transfer operators between a level and the next coarser one (nested,
/// aligned decompositions: coarse node I coincides with fine node 2I).
void inject_state(const FlowState& fine, FlowState& coarse);
/// Full weighting of the fine residual (ghosts exchanged) to coarse fluid nodes.
void restrict_residual(const FlowState& fine_r, const NodeFlags& coarse_flags, FlowState& coarse);
/// Adds the trilinear interpolation of the coarse correction (ghosts
/// exchanged) to the fine fluid nodes.
void prolong_correction(const FlowState& coarse_correction, const NodeFlags& fine_flags, FlowState& fine);
/// Turns into IB nodes the fluid nodes of a coarse level whose two neighbours along one
/// direction are both fixed, a body's node on at least one side (a gap one coarse cell wide):
/// the fine level alone converges such a gap. One pass over the exchanged flags, so freezing
/// never spreads; exchanges the result.
void freeze_pinched_nodes(NodeFlags& coarse_flags);

}  // namespace hibmpm
