#pragma once
// Plain non-dimensional parameters of the flow solver (NUMERICS §1). The
// caller scales the case; nothing here knows about units or case files.
#include "grid/index.hpp"

namespace hibmpm {

struct FluidParams {
  // Equations (paper Eq. 1, NUMERICS §1.1)
  double reynolds = 100.0;                 // Re
  double beta = 1.0;                       // artificial compressibility, Chorin form Gamma = diag(1/beta,1,1,1) (§1.1 item 2)
  Vec3 body_force{0.0, 0.0, 0.0};          // f (gravity or driving force) in the momentum equations (§1.1 item 5)
  bool ib_volume_flux_correction = false;  // §2.10: net volume flux through the fluid/IB faces held at its target:
  double ib_volume_growth = 0.0;           // the rate the bodies' enclosed volumes grow (0 for rigid bodies)

  // JST scalar fourth-difference dissipation (§1.5.1)
  double eps4_continuity = 1.0 / 32.0;     // epsilon^(4) in continuity (removes the checkerboard)
  double eps4_momentum = 0.0;              // epsilon^(4) in momentum (optional, needed at cell Re >> 2)
  double eps2 = 0.0;                       // second-difference dissipation, all equations (multigrid coarse levels only)

  // Pseudo time (§1.6.2-1.6.5)
  double cfl = 2.5;                        // convective/acoustic CFL of the local pseudo step
  double vnn = 0.5;                        // viscous (von Neumann) number of the local pseudo step
  bool point_implicit = true;              // §1.6.3; if false the pseudo step is clipped to dt
  bool residual_smoothing = false;         // IRS §1.6.5
  double smoothing_fallback_cfl = 0.0;     // > 0, smoothing off: a dual-time step that diverges is redone
                                           // smoothed at this CFL, kept for the rest of the run (FluidSolver::step)
  double cfl_star = 2.8;                   // unsmoothed CFL limit in epsilon = max(0, ((CFL/CFL*)^2 - 1)/4)
  int irs_sweeps = 2;                      // Jacobi sweeps of the smoothing operator
  int multigrid_levels = 1;                // FAS levels including the finest (1: the paper's single grid)
  int multigrid_cycle = 1;                 // coarse visits per level: 1 V-cycle, 2 W-cycle
  bool multigrid_freeze_gaps = false;      // coarse levels: freeze_pinched_nodes (multigrid.hpp)
  double multigrid_coarse_eps2 = 0.25;     // eps2 on the coarse levels (robust smoothing at high cell Re)
  int multigrid_coarsest_iterations = 0;   // coarsest level's iterations a visit; 0: auto_coarsest_iterations
  double multigrid_coarsest_cfl = 2.0;     // their CFL when more than one (capped by cfl)

  // Convergence per physical step (§1.7)
  bool extrapolate_guess = true;           // start the pseudo iterations from Q^n + (dt/dt_prev)(Q^n - Q^{n-1})
  int max_pseudo_iterations = 200;         // m_max
  double tol_divergence = 1e-4;            // ||div v||_inf
  double tol_residual_rel = 1e-3;          // ||R*_v||_inf / ||R*_v||_inf(m=1)
  double tol_residual_abs = 1e-6;          // ||R*_v / V||_inf absolute alternative
  double tol_update = 1e-6;                // ||v^{m+1} - v^m||_inf, velocity only
  double blowup_factor = 1e8;              // residual growth over its first value that counts as divergence
};

}  // namespace hibmpm
