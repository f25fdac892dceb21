#pragma once
// The case's [[body]] tables inside a flow run: surfaces built and checked from the case,
// placed and classified before every physical step (ImmersedBodies), the forces after it, and
// what the run writes of them: series.csv columns per body (reference point, its velocity,
// the force from the discrete momentum balance, the torque and the force from the surface
// tractions, SI), one .vtp per body and field output step, and the summary. Reference units inside, SI outside, as the
// rest of the run.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coupling/fsi.hpp"
#include "coupling/mpm_body_coupling.hpp"
#include "coupling/setup.hpp"
#include "ib/immersed_bodies.hpp"
#include "io/vtk.hpp"
#include "util/json.hpp"

namespace hibmpm {

/// Bodies of a case in SI units before the run's scaling is known (it depends on them).
struct CaseBodies {
  std::vector<NamedSurface> surfaces;
  std::vector<std::string> notes;  // repaired orientations
  double length = 0.0;             // first body's diameter (circumscribed about its box centre), 0 without bodies
  double speed = 0.0;              // largest speed of a body point over the run (m/s); rigid: estimate
  Aabb domain;                     // the grid's bounding box (m)
};

/// Builds and checks the case's bodies (inside `domain`, no overlap, and a moving body stays
/// inside the domain until time.end). Throws InputError naming the key.
CaseBodies case_bodies(const CaseFile& f, const CaseConfig& c, const Aabb& domain);

class FlowBodies {
 public:
  /// `grid`: the solver's grid (reference units); `bodies` from case_bodies().
  FlowBodies(const CaseConfig& c, const Scaling& s, const Grid& grid, CaseBodies bodies);

  int count() const { return bodies_ ? bodies_->count() : 0; }
  bool moving() const { return moving_; }
  /// Whether some body is rigid or an MPM body: its motion comes from the FSI coupling
  /// (coupling/fsi.hpp, coupling/mpm_body_coupling.hpp).
  bool coupled() const { return coupling_ != nullptr || mpm_ != nullptr; }
  /// Whether the §2.10 volume-flux correction is on (immersed_boundary.volume_flux_correction).
  bool volume_flux_correction() const { return flux_correction_; }

  /// Places and classifies the bodies at reference time t and installs the IB treatment.
  /// Collective.
  void update(FluidSolver& solver, double t);
  /// One physical step of the fluid with the bodies: placed by their prescribed motion, or
  /// advanced with the fluid by the coupling (case [coupling]). Collective; throws
  /// NumericalError when the fluid blows up. The report is the last fluid solve's, with
  /// pseudo_iterations counted over every solve of the step.
  StepReport advance(FluidSolver& solver, double dt);
  /// Non-empty once a free solid came within coupling.wall_gap spacings of the domain boundary, or
  /// would in its next step (coupling/wall_gap.hpp): the run ends there (no contact model yet).
  const std::string& stop_reason() const { return stop_reason_; }
  /// The coupling's report of the last step (its sub-iterations: coupling_history.csv).
  const CouplingReport& last_coupling() const { return last_coupling_; }
  /// Restart support of the coupled bodies (empty without them). restore() places them.
  std::vector<double> checkpoint() const;
  void restore(const std::vector<double>& data, const std::filesystem::path& file);
  /// Forces of every body from the solver's current state: the discrete momentum balance
  /// (ImmersedBodies::momentum_wrenches) and the surface tractions. Collective.
  void sample(const FluidSolver& solver);
  /// The MPM bodies with body[].start_with_flow take the initial flow's velocity u(x) at their
  /// points (reference units), and are placed with it.
  void start_with_flow(const std::function<Vec3(const Vec3&)>& u);

  /// series.csv columns and the values of the last sample (SI).
  std::vector<std::string> columns() const;
  void append_values(std::vector<double>& row) const;
  /// surfaces/<name>_<step>.vtp per body with pressure, traction, shear (Pa) per triangle and
  /// the surface velocity (m/s) per vertex; each added to `series` at `time_s`. Rank 0 writes.
  void write_surfaces(const std::filesystem::path& out, long long step, double time_s, TimeSeries& series) const;
  static std::filesystem::path surface_file(const std::filesystem::path& out, const std::string& name, long long step);
  const std::vector<std::string>& names() const { return names_; }
  /// Per-body entries of summary.json (last sample, last classification, IB update times).
  Json summary() const;

 private:
  Scaling scale_;
  /// Adds the last ImmersedBodies update to the summary's counters.
  void record_update();
  FreeRigidBody free_body(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density) const;
  FreeMpmBody membrane(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density,
                       const Vec3& gravity) const;
  FreeMpmBody soft_solid(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density,
                         const Vec3& gravity) const;
  /// The coupling's report of the step and its counters.
  void record_coupling(const CouplingReport& r);

  std::vector<std::string> names_, notes_;
  std::vector<std::string> shapes_;
  std::unique_ptr<ImmersedBodies> bodies_;
  std::unique_ptr<RigidBodyCoupling> coupling_;
  std::unique_ptr<MpmBodyCoupling> mpm_;
  std::vector<int> mpm_of_;              // per body: its index in mpm_, -1 if none
  std::vector<int> deformation_normal_;  // per body: the normal axis of the plane of D
  std::vector<bool> start_with_flow_;    // per body: body[].start_with_flow
  std::vector<double> mean_radius_;      // per body: mean vertex distance from the centroid at t = 0
  CouplingReport last_coupling_;
  long long coupling_solves_ = 0, coupling_steps_ = 0, coupling_unconverged_ = 0, coupling_fluid_limited_ = 0;
  Aabb domain_;        // of the grid nodes (reference units): a rigid body must stay inside
  double h_near_ = 0;  // longest grid edge near the bodies at t = 0
  double wall_gap_ = 0;  // coupling.wall_gap in reference units
  std::string stop_reason_;
  std::vector<SurfaceTraction> traction_;
  std::vector<Wrench> balance_;  // momentum balance
  double sample_time_ = 0.0;     // of the last sample (reference units)
  bool moving_ = false, flux_correction_ = false;
  bool root_ = false;
  double update_seconds_ = 0.0;
  long long updates_ = 0, fresh_nodes_ = 0, fresh_forced_ = 0;
};

}  // namespace hibmpm
