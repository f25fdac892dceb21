#pragma once
// Verification cases of the immersed-boundary layer with analytic solutions, shared by the
// tests (tests/ib) and the validation cases (app/validation): one implementation of each
// set-up, run and error measurement (as fluid/verification.hpp).
//
//  - circular Couette flow between two immersed cylinders on a Cartesian grid
#include <mpi.h>

#include "fluid/verification.hpp"
#include "ib/reconstruction.hpp"

namespace hibmpm::verification {

/// Inner cylinder r1 rotating with omega (immersed body 0, a closed cylinder), outer cylinder
/// r2 fixed (immersed body 1, a thick tube r2 .. r_tube whose outer wall lies outside the
/// domain, so every node outside r2 is solid), on the Cartesian box [-L, L]^2 x [0, nz h] with
/// n x n x nz nodes, periodic in z (the bodies extend beyond the period in z, so no body
/// crosses the seam inside the domain), no-slip box walls (inside the solid). Re = omega r1
/// (r2 - r1) / nu is passed as FluidParams::reynolds with length and velocity scales 1.
/// Exact: u_theta = A r + B / r (couette_exact).
struct CouetteIbSetup {
  int n = 33;
  double r1 = 0.5, r2 = 1.0, omega = 1.0, re = 10.0;
  double half_width = 1.2;
  int nz = 4;                // nodes along the periodic axis (multigrid needs nz / 2 >= 4 per coarsening)
  int multigrid_levels = 1;  // with nz = 4 the axis cannot be halved: single grid whatever is asked
  double tol_residual_abs = 1e-9;
  int max_iterations = 400000;
  /// segments of the faceted cylinders: max(256, segments_per_h * 2 pi r2 / h); the facet
  /// sagitta r pi^2 / (2 N^2) stays far below the O(h^2) flow error.
  int segments_per_h = 4;
};
struct CouetteIbRun {
  SteadyRun run;  // error over the fluid and IB nodes
  double h = 0.0;
  ReconstructionStats stats;
  long long fluid_nodes = 0;
  double torque = 0.0, torque_exact = 0.0;  // z torque on the inner cylinder per unit length
  double wall_setup = 0.0;                  // classification + stencils (s)
};
CouetteIbRun couette_ib_run(MPI_Comm comm, const CouetteIbSetup& s);

}  // namespace hibmpm::verification
