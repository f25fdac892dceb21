#pragma once
// The case as typed plain data in SI units, after the cross-key checks that
// the per-key schema cannot express (periodic pairs, grid-type requirements,
// contradictory boundary conditions). Physics code is built from these.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "grid/generators.hpp"
#include "io/case_file.hpp"

namespace hibmpm {

struct GridConfig {
  std::string type;  // cartesian | annulus | plot3d
  Int3 nodes{};
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();
  std::array<Stretching, 3> stretch{};
  double r_inner = 0.5, r_outer = 1.0;
  std::filesystem::path file;  // absolute after resolution
  std::string format;
  double scale = 1.0;
  Vec3 period = Vec3::Zero();
  Int3 ranks{};
  std::array<bool, 3> periodic{};
};

enum class FaceKind { wall, moving_wall, inflow, outflow, convective, slip, periodic };

struct FaceCondition {
  FaceKind kind = FaceKind::wall;
  Vec3 velocity = Vec3::Zero();
  bool parabolic = false;
  double pressure = 0.0;
};

struct BoundaryPatch {
  Vec3 lo, hi;
  FaceCondition condition;
};

struct FaceConfig {
  FaceCondition condition;
  std::vector<BoundaryPatch> patches;
};

struct FluidConfig {
  double density = 1.0, viscosity = 1.0;
  Vec3 gravity = Vec3::Zero();
  Vec3 body_force = Vec3::Zero();
  double reference_length = 0.0, reference_velocity = 0.0;
  bool initial_wall_shear = false;  // fluid.initial = "wall_shear"
};

// Initialised members: a solid-only case never reads [solver], and its
// CaseConfig is still copied whole.
struct SolverConfig {
  std::string pseudo_scheme, time_scheme;
  double beta = 0.0, cfl = 0.0, vnn = 0.0, dissipation = 0.0, momentum_dissipation = 0.0;
  bool residual_smoothing = false;
  double smoothing_fallback_cfl = 0.0;
  int multigrid_levels = 1;
  std::string multigrid_cycle;
  bool multigrid_freeze_gaps = false;
  int multigrid_coarsest_iterations = 0;
  double multigrid_coarsest_cfl = 0.0;
  int max_pseudo_iterations = 0;
  double rel_tol = 0.0, abs_tol = 0.0, div_tol = 0.0, update_tol = 0.0;
};

struct ImmersedBoundaryConfig {
  std::string profile = "quadratic";
  bool viscous_pressure = false;
  bool all_fluid_probe = false;
  double search_radius = 2.0, traction_probe = 1.5;  // grid spacings
  std::string volume_flux_correction = "auto";
};

struct CouplingConfig {
  std::string scheme = "strong";  // "explicit" or "strong"
  double tolerance = 1e-4, relaxation = 0.5;
  int max_iterations = 20;
  bool aitken = true, predictor = true;
  double wall_gap = 3.0;  // grid spacings
  std::string membrane_load = "balance";  // or "probes"
  bool quasi_newton = false;              // IQN-ILS instead of Aitken (strong scheme)
  bool reuse_relaxation = false;          // Aitken: each step from the last step's first factor
  bool fluid_limited = false;             // a sub-iteration whose fluid solve needs no iteration ends the step
  double first_solve_tolerance_factor = 1.0;  // a step's first fluid solve at per-step tests this much looser
};

struct TimeConfig {
  bool steady = false;
  double dt = 1.0, end = 1.0;
  long long max_steps = 0;
};

struct OutputConfig {
  std::filesystem::path dir;
  int field_every = 10, csv_every = 1, checkpoint_every = 100;
  bool metrics = false;
  bool pseudo_history = false;
  bool coupling_history = false;
};

struct MonitorConfig {
  std::string name;
  Vec3 position;
  std::vector<std::string> quantities;
};

/// One [[body]]: its surface (generated or read), placement, dynamics and material.
struct BodyConfig {
  std::string name, shape, model;
  std::filesystem::path file;  // absolute after resolution (`mesh`)
  int triangles = 1000;
  double radius = 0.5, length = 1.0, scale = 1.0;
  Vec3 radii = Vec3::Constant(0.5), size = Vec3::Ones();
  Vec3 center = Vec3::Zero();
  Vec3 rotation_deg = Vec3::Zero();  // about x, then y, then z
  Vec3 velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
  std::array<std::string, 3> velocity_function, angular_velocity_function;  // "" = the constant
  bool two_sided = false;
  bool start_with_flow = false;  // an MPM body's points start with the initial flow's velocity
  int deformation_normal = 2;  // axis (0, 1, 2) normal to the plane of a membrane's D and angle
  double density = 0.0;
  std::string law, membrane_model;
  double c1 = 0.0, c2 = 0.0, bulk_modulus = 0.0, thickness = 0.0, surface_modulus = 0.0;
  double cell_size = 0.0, point_spacing = 0.0, flip_ratio = 0.99, cfl = 0.2, damping = 0.0;
  bool subcycling = true;
  double pressure = 0.0, ramp_time = 0.0, ramp_onset = 0.0;
  double volume_stretch = 1.0;  // a membrane in a flow: its enclosed volume grows to volume_stretch^3 times
  /// Its motion is integrated by the FSI coupling (rigid, MPM solid, membrane).
  bool coupled() const { return model == "rigid" || model == "mpm_solid" || model == "membrane"; }
  /// Prescribed motion, or coupled().
  bool moving() const;
};

struct CaseConfig {
  std::string name, description;
  std::filesystem::path case_file;
  GridConfig grid;
  FluidConfig fluid;
  SolverConfig solver;
  ImmersedBoundaryConfig ib;
  CouplingConfig coupling;
  TimeConfig time;
  std::array<FaceConfig, 6> faces;  // xmin, xmax, ymin, ymax, zmin, zmax
  std::size_t body_count = 0;
  std::vector<BodyConfig> bodies;
  /// No [grid] and no [fluid]: the bodies are run alone (grid, fluid, boundaries unused).
  bool solid_only = false;
  OutputConfig output;
  std::vector<MonitorConfig> monitors;
  /// The direction whose two faces are both moving walls (the first), -1 if none.
  int shear_axis() const {
    for (int d = 0; d < 3; ++d)
      if (faces[2 * d].condition.kind == FaceKind::moving_wall &&
          faces[2 * d + 1].condition.kind == FaceKind::moving_wall)
        return d;
    return -1;
  }
};

/// Builds the typed case; throws InputError naming file, line and key.
CaseConfig build_case_config(const CaseFile& file);

FaceKind face_kind_from_string(const std::string& s);
const char* to_string(FaceKind k);

}  // namespace hibmpm
