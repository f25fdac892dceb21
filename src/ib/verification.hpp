#pragma once
// Verification cases of the immersed-boundary layer with analytic solutions, shared by the
// tests (tests/ib) and the validation cases (app/validation): one implementation of each
// set-up, run and error measurement (as fluid/verification.hpp).
//
//  - circular Couette flow between two immersed cylinders on a Cartesian grid
//  - steady flow past a fixed sphere, and a sphere rotating in fluid at rest
//  - Stokes flow through a simple cubic array of fixed spheres
#include <mpi.h>

#include <functional>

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
  /// NUMERICS §2.4: both cylinders are two-sided membranes, so there is fluid inside the inner
  /// one (exact: rigid rotation, u_theta = omega r) and between the tube and the box walls
  /// (exact: rest), each an enclosed region of its own.
  bool two_sided = false;
};
struct CouetteIbRun {
  SteadyRun run;  // error over the fluid and IB nodes between the cylinders
  double h = 0.0;
  ReconstructionStats stats;
  long long fluid_nodes = 0;
  /// z torque on the inner cylinder per unit length: the momentum balance of its IB and solid
  /// nodes (ImmersedBodies::momentum_wrenches), and the probe tractions on its side wall
  double torque = 0.0, torque_surface = 0.0, torque_exact = 0.0;
  double wall_setup = 0.0;                  // classification + stencils (s)
  /// two_sided: the velocity error over the fluid and IB nodes inside the inner cylinder and
  /// outside the tube; triangles of the inner side wall probed on both sides (torque_surface
  /// is then the membrane load, outer minus inner traction)
  ErrorNorms core, corners;
  long long probed_inside = 0, probed = 0;
};
CouetteIbRun couette_ib_run(MPI_Comm comm, const CouetteIbSetup& s);

/// Sphere of diameter 1 at the origin on a Cartesian grid with `band` stretching: uniform
/// spacing h <= 1 / points_per_diameter in a box around the sphere (and its wake), spacing
/// growing about linearly outside it. Lengths in diameters.
///  - stream (rotating = false): uniform inflow U = 1 along x at x = -upstream, outflow
///    (zero gradient, p = 0) at x = downstream, slip sides at +-half_width; Re = U d / nu.
///  - rotating: the sphere turns about z with Omega a = 1 in fluid at rest inside open faces
///    (outflow: p = 0, zero normal velocity gradient) at +-half_width in every direction;
///    Re = Omega a^2 / nu; exact Stokes torque 8 pi mu Omega a^3 (the swirl decays as (a/r)^2:
///    u = 0.01 Omega a at 5 d; a concentric no-slip wall there would raise the torque by 1e-3).
struct SphereFlowSetup {
  bool rotating = false;
  double re = 100.0;
  int points_per_diameter = 16;
  double upstream = 7.5, downstream = 15.0, half_width = 7.5;
  double band_upstream = 0.75, band_downstream = 1.75, band_side = 0.75;  // uniform box (from the centre)
  /// Growth ratio minus one of the spacing outside the band at 16 points per diameter; it fixes
  /// the map of each axis, so refining the grid refines one map.
  double growth = 0.15;
  int multigrid_levels = 4;
  int max_cycles = 4000;
  double relative_drop = 1e-6;   // of the momentum residual
  double tol_divergence = 1e-6;  // ||div v||_inf
  double edge_over_h = 0.7;      // mean triangle edge of the icosphere over h
  ReconstructionOptions reconstruction;
  bool volume_flux_correction = false;  // FluidParams::ib_volume_flux_correction (NUMERICS §2.10)
};
struct SphereFlowRun {
  SteadyRun run;
  Int3 nodes{0, 0, 0};
  double h = 0.0;  // band spacing
  int triangles = 0;
  ReconstructionStats stats;
  SurfaceTraction traction;  // on the sphere (probe method, NUMERICS §2.11)
  double cd = 0.0;           // F_x / (rho U^2 pi d^2 / 8)
  double cd_pressure = 0.0;  // its pressure part (the rest is skin friction)
  double cd_near_probe = 0.0;  // the same with the probes at 0.75 h and 1.5 h (sensitivity to d)
  /// The same from the momentum balance of the whole domain (stream): the x momentum and
  /// stress fluxes through the inflow and outflow planes (the slip sides carry none); a check
  /// of the surface integral that does not depend on the probes.
  double cd_momentum = 0.0;
  double cd_control_box = 0.0;  // the momentum balance of a box of grid planes within 0.2 d of the sphere
  double cd_ib_balance = 0.0;   // ImmersedBodies::momentum_wrenches: the flux into the IB and solid nodes
  double volume_flux_imbalance = 0.0;  // outflow / inflow volume flux - 1 (the IB's net source)
  /// z torque (rotating): momentum balance (ImmersedBodies::momentum_wrenches), probe tractions
  double torque = 0.0, torque_surface = 0.0, torque_exact = 0.0;
  double recirculation_length = -1.0;       // L/d on the wake axis (stream; -1: no reversed flow)
  std::vector<double> axis_x, axis_u;       // u on the wake axis y = z = 0 (stream)
  /// The mid-plane z = 0 (stream): node coordinates along x and y, u and v at node (i, j) at
  /// index j * plane_x.size() + i (the wake streamlines).
  std::vector<double> plane_x, plane_y, plane_u, plane_v;
  double wall_setup = 0.0;
};
SphereFlowRun sphere_flow_run(MPI_Comm comm, const SphereFlowSetup& s);

/// The case files' default IB reconstruction (immersed_boundary.profile = "quadratic",
/// viscous_pressure = false, all_fluid_probe = false).
ReconstructionOptions case_file_reconstruction();

/// Drag coefficient K = F / (6 pi mu a U) of a simple cubic array of spheres at volume fraction
/// c in Stokes flow (U the mean velocity over the cell, F the force on one sphere, balancing the
/// mean pressure gradient over the whole cell): the series of Sangani & Acrivos (1982, Int. J.
/// Multiphase Flow 8:343), which extends Hasimoto's (1959) and gives Zick & Homsy's (1982, JFM
/// 115:13, Table 2) K = 2.008 at c = 0.027 and 2.810 at c = 0.064 to four digits.
double simple_cubic_array_drag(double c);

/// Sphere of diameter 1 at the centre of the fully periodic cube [-L/2, L/2]^3 (a simple cubic
/// array), n = L * points_per_diameter nodes a side, the fluid driven along x by the body force
/// f = 6 pi mu a K(c) / L^3 (simple_cubic_array_drag), so that the exact mean velocity over the
/// cell is 1; Re = U d / nu.
struct StokesArraySetup {
  double re = 0.1;
  double cell = 2.0;  // L in diameters: c = pi / (6 L^3) = 0.0654 at L = 2
  int points_per_diameter = 16;
  int multigrid_levels = 3;
  int max_cycles = 8000;
  double relative_drop = 1e-7;
  double tol_divergence = 1e-6;
  double edge_over_h = 0.7;
  ReconstructionOptions reconstruction = case_file_reconstruction();  // what `hibmpm run` uses
};
struct StokesArrayRun {
  SteadyRun run;
  int nodes = 0;  // a side
  double h = 0.0;
  int triangles = 0;
  double concentration = 0.0, k_exact = 0.0;
  double mean_velocity = 0.0;  // over all nodes of the cell (zero in the body)
  double k = 0.0;              // f L^3 / (6 pi mu a U)
  /// The x force on the sphere from the momentum balance (ImmersedBodies::momentum_wrenches)
  /// over f (L^3 - V_mesh), the body force on all the fluid: 1 at convergence.
  double balance_over_driving = 0.0;
};
StokesArrayRun stokes_array_run(MPI_Comm comm, const StokesArraySetup& s);
/// A sphere of diameter 1 started impulsively at t = 0 with U = 1 along +x through fluid at
/// rest, for `travel` diameters; Re = U d / nu. Band-stretched Cartesian grid whose uniform
/// band covers the whole path; slip sides at +-half_width, fluid at rest ahead (zero-velocity
/// inflow at x = travel + ahead), outflow behind (x = -behind). The bodies are reclassified
/// before every physical step (ImmersedBodies), dt = body_cfl h / U; the drag comes from the
/// surface tractions (probe method) after every step.
struct TranslatingSphereSetup {
  double re = 20.0;
  int points_per_diameter = 12;
  double travel = 10.0;
  double behind = 5.0, ahead = 7.5, half_width = 5.0;
  double body_cfl = 0.5;
  double growth = 0.15;  // as SphereFlowSetup
  int multigrid_levels = 3;
  int max_cycles = 200;  // per physical step
  double beta = 0.0;     // artificial compressibility; <= 0: (6 U / dt)^2, fast pseudo convergence at small dt
  double tol_residual_rel = 1e-3;  // per physical step (also tol_divergence below)
  double tol_divergence = 1e-4;
  double tol_update = 1e-5;
  double edge_over_h = 0.7;
  ReconstructionOptions reconstruction;
  bool volume_flux_correction = true;  // NUMERICS §2.10; halves the pseudo iterations per step here
};
struct TranslatingSphereRun {
  Int3 nodes{0, 0, 0};
  double h = 0.0, dt = 0.0, beta = 0.0;
  int triangles = 0;
  std::vector<double> t, cd, cd_pressure;  // after every step (drag along -x), surface tractions
  std::vector<double> cd_balance;          // the same from the discrete momentum balance
  std::vector<int> cycles;                 // multigrid cycles of every step
  /// Volume flux out through the outflow plane over U pi d^2 / 4, every step: the IB's net volume
  /// source (a rigid body displaces no net volume, so it would be 0 with exact mass conservation).
  std::vector<double> outflow_flux;
  double max_divergence = 0.0;             // ||div v||_inf at the end of a step, max over the steps
  double cd_mean = 0.0;                    // over the last 2 diameters of travel
  double force_oscillation = 0.0;          // peak-to-peak Cd over the last 2 diameters / cd_mean
  double cd_balance_mean = 0.0, force_oscillation_balance = 0.0;  // the same for cd_balance
  int pseudo_iterations = 0;               // summed over the steps
  int unconverged_steps = 0;
  long long fresh_nodes = 0, fresh_forced = 0, dead_nodes = 0;  // summed over the steps
  double wall_update = 0.0;  // classification + reconstruction set-up, summed (s)
  double wall_seconds = 0.0;
};
TranslatingSphereRun translating_sphere_run(MPI_Comm comm, const TranslatingSphereSetup& s,
                                            const std::function<void(int, int)>& progress = {});

/// Band-stretched axis [lo, hi] with the uniform band [band_lo, band_hi], spacing at most h
/// there, node count 1 + a multiple of `multiple` (multigrid); beta from the growth ratio at h0.
struct BandAxis {
  Stretching stretch;
  int nodes = 0;
  double h = 0.0;  // actual band spacing
};
BandAxis band_axis(double lo, double hi, double band_lo, double band_hi, double h, double growth_at_h0, double h0,
                   int multiple);

}  // namespace hibmpm::verification
