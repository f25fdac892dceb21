#pragma once
// Verification problems of the solid module with known answers, shared by the unit tests
// (tests/solid) and `hibmpm validate` (app/validation/solid.cpp) so both run one implementation.
//   inflation:       thin Mooney-Rivlin sphere under internal pressure (paper §5.1, Eq. 25 in the
//                    standard convention, /work/shared/reference/balloon_mooney_rivlin)
//   bar vibration:   free-free axial first mode of an elastic bar, period 2L/c, energy drift
//   free body:       spinning, translating elastic sphere, momentum conservation
//   rigid vs stiff:  sphere under gravity and a linear surface drag, rigid body vs stiff MPM body
#include <vector>

#include "solid/mpm_solver.hpp"
#include "solid/rigid_body.hpp"

namespace hibmpm {

// ---- inflation -------------------------------------------------------------------------------

/// Analytic thin-sphere pressure p = 4 (h0/r0)(1/l - 1/l^7)(C1 + C2 l^2) (standard convention).
double balloon_pressure(const MembraneMooneyRivlin& law, double r0, double lambda);

struct InflationSetup {
  MembraneMooneyRivlin law{40.0, 20.0, 0.01};  ///< the paper's c1 = 20, c2 = 10 in the standard convention
  double r0 = 1.0;
  double areal_density = 1.0;
  double cell_factor = 1.5;  ///< background cell = factor x mean edge (NUMERICS §3.4: 1-2)
  double damping = 0.3;      ///< local damping of the dynamic relaxation (NUMERICS §3.6)
  double vtol = 1e-5;        ///< equilibrium when max |v| < vtol x membrane wave speed
  long max_steps = 20000;    ///< per pressure level
};

struct InflationPoint {
  double pressure;       ///< applied internal pressure
  double lambda_exact;   ///< stretch of the analytic curve at that pressure
  double lambda;         ///< computed stretch: mean vertex radius / r0
  double lambda_volume;  ///< computed stretch from the enclosed volume, (V / V0)^(1/3)
  long steps;            ///< relaxation steps at this level
  bool converged;        ///< reached the velocity tolerance within max_steps
};

struct InflationRun {
  int triangles = 0;
  double seconds = 0.0;
  std::vector<InflationPoint> points;
};

/// Icosphere of the given frequency (20 f^2 triangles), inflated through the pressures
/// p(lambda) of `lambdas` in order, each level relaxed from the previous state (quasi-static).
InflationRun inflate_sphere(int frequency, MembraneModel model, const std::vector<double>& lambdas,
                            const InflationSetup& setup = {});

// ---- bar vibration ---------------------------------------------------------------------------

/// Free-free bar [0, L] x [0, b]^2, L = 1, b = 2 h, E = rho = 1, nu = 0 (the 1-D bar speed is then
/// also the P-wave speed), started in mode 1, v = v0 cos(pi x / L): period 2L/c.
struct BarSetup {
  int cells = 40;       ///< background cells along the bar (2 points per cell and direction)
  double flip = 1.0;    ///< FLIP fraction
  int periods = 10;
  double amplitude = 1e-4;  ///< v0 / c
  int samples = 400;        ///< history samples kept over the run
};

struct BarResult {
  double period = 0.0, period_exact = 0.0;
  double energy_drift = 0.0;  ///< max over the run of |E(t) - E0| / E0, E = kinetic + strain
  long steps = 0, points = 0;
  double seconds = 0.0;
  std::vector<double> t, displacement, energy;  ///< sampled history: end separation change, total energy
};

BarResult bar_vibration(const BarSetup& setup);

// ---- free body -------------------------------------------------------------------------------

struct FreeBodySetup {
  Transfer transfer = Transfer::Apic;
  double flip = 1.0;
  double mass_cutoff = 0.0;
  int steps = 1000;
  int frequency = 7;  ///< surface of the sphere R = 0.5 that is filled with points
  double h = 0.1;
};

struct FreeBodyResult {
  double dP = 0.0, dL = 0.0, dE = 0.0;  ///< relative changes of |P|, |L| (vectors) and total energy
  long points = 0;
  double seconds = 0.0;
};

FreeBodyResult free_body(const FreeBodySetup& setup);

// ---- rigid body vs stiff MPM body ------------------------------------------------------------

/// Per-vertex linear drag f_s = -c A_s v_s (A_s the lumped current area): a velocity-dependent
/// surface traction -c v.
std::vector<Vec3> linear_drag_forces(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                                     const std::vector<Tri>& tris, double c);

struct DragSetup {
  int frequency = 7;
  double radius = 0.5, density = 1.0;
  double drag = 0.5;             ///< c of the traction -c v
  double young = 2e4, poisson = 0.3;  ///< elastic strain ~ 1.6e-4 under these loads
  double h = 0.1;                ///< MPM background cell (points at h/2)
  double dt = 1e-3;              ///< coupling step: forces from the state at its start (explicit)
  double end = 2.0;
  /// Initial spin: 0 by default, because a spinning MPM body shows strains of a few 1e-3 that do
  /// not shrink with the stiffness (rotation artefacts of the trilinear transfers, see
  /// docs/validation.md); the symmetric drag gives no torque, so the trajectory does not depend on it.
  Vec3 velocity{1.0, 0.0, 0.5}, omega{0.0, 0.0, 0.0}, gravity{0.0, 0.0, -1.0};
  int samples = 200;
};

struct DragResult {
  std::vector<double> t;
  std::vector<Vec3> rigid, mpm;  ///< centre-of-mass trajectories
  double max_rel_diff = 0.0;     ///< max |x_rigid - x_mpm| / max |x_rigid - x_rigid(0)|
  double max_strain = 0.0;       ///< max over interior points and time of |E| (Frobenius) in the MPM body
  double max_strain_surface = 0.0;  ///< the same over the surface points
  double mass_rel_diff = 0.0;    ///< MPM mass / polyhedron mass - 1
  long mpm_points = 0, mpm_steps = 0;
  double seconds = 0.0;
};

DragResult rigid_vs_stiff(const DragSetup& setup);

}  // namespace hibmpm
