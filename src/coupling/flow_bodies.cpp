#include "coupling/flow_bodies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "coupling/wall_gap.hpp"
#include "ib/mesh_checks.hpp"
#include "solid/material_points.hpp"
#include "solid/shape_measures.hpp"
#include "util/errors.hpp"
#include "util/expression.hpp"

namespace hibmpm {

namespace fs = std::filesystem;

namespace {

// Prescribed motion of body b in units of length L and velocity U (time L/U); L = U = 1 gives
// SI. Time functions are case expressions of t in seconds.
PrescribedMotion prescribed_motion(const BodyConfig& b, double L, double U, double panel) {
  const double T = L / U;
  PrescribedMotion m;
  m.center0 = b.center / L;
  m.velocity = b.velocity / U;
  m.angular_velocity = b.angular_velocity * T;
  m.panel = panel;
  auto function = [T](const std::array<std::string, 3>& texts, const Vec3& constant,
                      double to_units) -> PrescribedMotion::Function {
    if (std::all_of(texts.begin(), texts.end(), [](const std::string& s) { return s.empty(); })) return {};
    std::array<std::optional<Expression>, 3> e;
    for (int d = 0; d < 3; ++d)
      if (!texts[d].empty()) e[d] = Expression::parse(texts[d]);
    return [e, constant, to_units, T](double t) {
      Vec3 v;
      for (int d = 0; d < 3; ++d) v[d] = e[d] ? (*e[d])(t * T) * to_units : constant[d] * to_units;
      return v;
    };
  };
  m.velocity_of_t = function(b.velocity_function, b.velocity, 1.0 / U);
  m.angular_velocity_of_t = function(b.angular_velocity_function, b.angular_velocity, T);
  return m;
}

// Longest grid edge among the nodes in `box` (the spacing the IB search and probes scale with).
double spacing_near(const Grid& g, const Aabb& box) {
  double h = 0.0;
  const Box& own = g.owned();
  const Box& gh = g.ghosted();
  for_each(own, [&](int i, int j, int k) {
    const Vec3 x = g.x(i, j, k);
    if ((x.array() < box.lo.array()).any() || (x.array() > box.hi.array()).any()) return;
    for (int d = 0; d < 3; ++d) {
      Int3 n{i, j, k};
      ++n[d];
      if (n[d] < g.n()[d] && gh.contains(n[0], n[1], n[2])) h = std::max(h, (g.x(n[0], n[1], n[2]) - x).norm());
    }
  });
  MPI_Allreduce(MPI_IN_PLACE, &h, 1, MPI_DOUBLE, MPI_MAX, g.comm());
  return h;
}

// The MPM settings of an MPM body in reference units: its background cell (mpm.cell_size, or
// the mean edge of its surface m, already in reference units), anchored at its centre.
MpmParams mpm_params(const BodyConfig& b, const SurfaceMesh& m, double length, const Vec3& net_weight) {
  double edge = 0.0;
  for (const Tri& t : m.triangles) edge += (m.vertices[t[1]] - m.vertices[t[0]]).norm();
  edge /= double(m.triangles.size());
  MpmParams prm;
  prm.h = b.cell_size > 0.0 ? b.cell_size / length : edge;
  prm.grid_anchor = b.center / length;
  prm.flip = b.flip_ratio;
  prm.cfl = b.cfl;
  prm.local_damping = b.damping;
  prm.gravity = net_weight;
  return prm;
}

}  // namespace

CaseBodies case_bodies(const CaseFile& f, const CaseConfig& c, const Aabb& domain) {
  CaseBodies out;
  out.domain = domain;
  out.surfaces = flow_body_surfaces(f, c, domain, &out.notes);
  if (out.surfaces.empty()) return out;
  // Diameter of the sphere about the bounding-box centre through the farthest vertex: exactly
  // the diameter of a generated sphere.
  const Aabb first = bounding_box(out.surfaces[0].mesh.vertices);
  const Vec3 mid = 0.5 * (first.lo + first.hi);
  for (const Vec3& x : out.surfaces[0].mesh.vertices) out.length = std::max(out.length, 2.0 * (x - mid).norm());
  const double end = c.time.steady ? 0.0 : c.time.end;
  const long long steps = c.time.steady ? 0 : std::llround(c.time.end / c.time.dt);
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    if (const double s = c.bodies[b].volume_stretch; s > 1.0) {  // the inflated membrane must fit, too
      SurfaceMesh inflated = out.surfaces[b].mesh;
      Vec3 mean = Vec3::Zero();
      for (const Vec3& x : inflated.vertices) mean += x;
      mean /= double(inflated.vertices.size());
      for (Vec3& x : inflated.vertices) x = mean + s * (x - mean);
      try {
        check_inside_domain(inflated, out.surfaces[b].source, domain);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}inflated by its load.volume_stretch = {:g}: {}; enlarge the domain",
                                     f.where(fmt::format("body[{}].load.volume_stretch", b)), s, e.what()));
      }
    }
    if (c.bodies[b].model == "rigid" || c.bodies[b].model == "mpm_solid") {
      // Its motion is unknown: the settling velocity scale sqrt(|g| d |rho_s / rho_f - 1|).
      const double ratio = c.bodies[b].density / c.fluid.density;
      out.speed = std::max(out.speed, c.bodies[b].velocity.norm() +
                                          std::sqrt(c.fluid.gravity.norm() * out.length * std::fabs(ratio - 1.0)));
      continue;
    }
    if (!c.bodies[b].moving()) continue;
    const PrescribedMotion m = prescribed_motion(c.bodies[b], 1.0, 1.0, 0.25 * c.time.dt);
    out.speed = std::max(out.speed, m.max_speed(out.surfaces[b].mesh, end));
    // The body must stay inside the domain over the run (checked at up to 2000 times).
    const long long samples = std::clamp(steps, 1LL, 2000LL);
    SurfaceMesh placed;
    for (long long s = 1; s <= samples; ++s) {
      const double t = end * double(s) / double(samples);
      m.place(out.surfaces[b].mesh, t, placed);
      try {
        check_inside_domain(placed, out.surfaces[b].source, domain);
      } catch (const InputError& e) {
        throw InputError(
            fmt::format("{}at t = {:.6g} s of the prescribed motion: {}; enlarge the domain, change "
                        "the motion or shorten time.end",
                        f.where(fmt::format("body[{}].velocity", b)), t, e.what()));
      }
    }
  }
  return out;
}

FlowBodies::FlowBodies(const CaseConfig& c, const Scaling& s, const Grid& grid, CaseBodies bodies)
    : scale_(s), notes_(std::move(bodies.notes)), root_(mpi_rank(grid.comm()) == 0) {
  if (bodies.surfaces.empty()) return;
  std::vector<SurfaceMesh> at_rest;
  std::vector<PrescribedMotion> motion;
  std::vector<FreeRigidBody> free;
  std::vector<FreeMpmBody> mpm;
  const Vec3 g = c.fluid.gravity * s.length / (s.velocity * s.velocity);
  Aabb near;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    names_.push_back(c.bodies[b].name);
    shapes_.push_back(c.bodies[b].shape);
    deformation_normal_.push_back(c.bodies[b].deformation_normal);
    start_with_flow_.push_back(c.bodies[b].start_with_flow);
    SurfaceMesh m = bodies.surfaces[b].mesh;
    for (Vec3& x : m.vertices) x /= s.length;
    mean_radius_.push_back(mean_vertex_radius(m.vertices));
    const Aabb box = bounding_box(m.vertices);
    near.add(box.lo), near.add(box.hi);
    if (c.bodies[b].model == "rigid") free.push_back(free_body(c.bodies[b], int(b), m, c.fluid.density));
    const bool is_mpm = c.bodies[b].model == "membrane" || c.bodies[b].model == "mpm_solid";
    mpm_of_.push_back(is_mpm ? int(mpm.size()) : -1);
    if (c.bodies[b].model == "membrane") mpm.push_back(membrane(c.bodies[b], int(b), m, c.fluid.density, g));
    if (c.bodies[b].model == "mpm_solid") mpm.push_back(soft_solid(c.bodies[b], int(b), m, c.fluid.density, g));
    at_rest.push_back(std::move(m));
    motion.push_back(prescribed_motion(c.bodies[b], s.length, s.velocity, 0.25 * c.time.dt / s.time()));
    moving_ = moving_ || c.bodies[b].moving();
  }
  domain_.lo = bodies.domain.lo / s.length;
  domain_.hi = bodies.domain.hi / s.length;
  const Aabb box = near.grown(0.1 * (near.hi - near.lo).maxCoeff());
  const double h = spacing_near(grid, box);
  h_near_ = h;
  for (const FreeMpmBody& m : mpm)
    if (!m.is_membrane() && m.solid.params().h < h)
      notes_.push_back(fmt::format(
          "body '{}': its MPM cell ({:.3g} m) is finer than the fluid spacing near the bodies ({:.3g} m); the fluid "
          "cannot hold the solid's sub-cell modes and the strong coupling may not converge (docs/fsi.md, \"Soft "
          "solids\")",
          names_[m.ib_index], m.solid.params().h * s.length, h * s.length));
  wall_gap_ = c.coupling.wall_gap * h;
  ImmersedBodiesOptions opt;
  for (auto pr : {ReconstructionOptions::Profile::linear, ReconstructionOptions::Profile::quadratic,
                  ReconstructionOptions::Profile::curved})
    if (c.ib.profile == profile_name(pr)) opt.reconstruction.profile = pr;
  opt.reconstruction.viscous_pressure = c.ib.viscous_pressure;
  opt.reconstruction.require_all_fluid = c.ib.all_fluid_probe;
  opt.search_radius = c.ib.search_radius * h;
  opt.traction_probe = c.ib.traction_probe;
  opt.two_sided = !c.bodies.empty() && c.bodies[0].two_sided;  // all or none (checked with the case)
  flux_correction_ = c.ib.volume_flux_correction == "on" || (c.ib.volume_flux_correction == "auto" && moving_);
  bodies_ = std::make_unique<ImmersedBodies>(grid, std::move(at_rest), std::move(motion), opt);
  if (free.empty() && mpm.empty()) return;
  CouplingOptions copt;
  copt.scheme = c.coupling.scheme == "explicit" ? CouplingScheme::explicit_staggered : CouplingScheme::strong;
  copt.tolerance = c.coupling.tolerance;
  copt.max_iterations = c.coupling.max_iterations;
  copt.initial_relaxation = c.coupling.relaxation;
  copt.aitken = c.coupling.aitken;
  copt.reuse_relaxation = c.coupling.reuse_relaxation;
  copt.fluid_limited = c.coupling.fluid_limited;
  copt.first_solve_tolerance_factor = c.coupling.first_solve_tolerance_factor;
  copt.quasi_newton = c.coupling.quasi_newton;
  copt.predictor = c.coupling.predictor;
  if (!mpm.empty()) {
    mpm_ = std::make_unique<MpmBodyCoupling>(
        *bodies_, std::move(mpm), copt,
        c.coupling.membrane_load == "probes" ? MembraneLoad::probes : MembraneLoad::balance);
    mpm_->place_bodies();
  }
  if (free.empty()) return;
  coupling_ = std::make_unique<RigidBodyCoupling>(*bodies_, std::move(free), g, copt);
  coupling_->place_bodies();
}

void FlowBodies::start_with_flow(const std::function<Vec3(const Vec3&)>& u) {
  if (!mpm_) return;
  for (int k = 0; k < mpm_->count(); ++k)
    if (start_with_flow_[std::size_t(mpm_->body(k).ib_index)]) mpm_->set_velocity(k, u);
  mpm_->place_bodies();  // once, for all bodies
}

// A membrane in reference units (fluid density 1, length and speed of the run): its vertices
// are the material points, its mass the membrane's rho_s h0 per area, its weight less the
// buoyancy of its own material (the fluid inside is the fluid's).
FreeMpmBody FlowBodies::membrane(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density,
                                 const Vec3& gravity) const {
  const double L = scale_.length, stress = scale_.pressure() * L;  // membrane forces per length
  const MpmParams prm = mpm_params(b, m, L, net_gravity(gravity, b.density / fluid_density));
  MembraneLaw law = MembraneMooneyRivlin{b.c1 * b.thickness / stress, b.c2 * b.thickness / stress, 1.0};
  if (b.law == "neo_hookean") law = MembraneNeoHookean{b.surface_modulus / stress};
  const MembraneModel model = b.membrane_model == "edge" ? MembraneModel::Edges : MembraneModel::Triangles;
  FreeMpmBody f{index, MpmSolver(m, law, b.density * b.thickness / (fluid_density * L), model, prm), 0.0,
                b.volume_stretch, LoadRamp{b.ramp_time / scale_.time(), b.ramp_onset / scale_.time()}};
  for (Vec3& v : f.solid.points().v) v = b.velocity / scale_.velocity;
  return f;
}

// A volumetric MPM solid in reference units (fluid density 1, stresses per rho_f U^2): points on
// a lattice centred on the body's centre filling its surface, the surface vertices added as
// points that carry the fluid's load (the paper's surface MPs, §3.2), its weight less its
// buoyancy as a body force (the fluid solves for the dynamic pressure; the hydrostatic part of
// the surface load and the fluid's weight inside balance in an isotropic stress that a nearly
// incompressible solid hardly feels).
FreeMpmBody FlowBodies::soft_solid(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density,
                                   const Vec3& gravity) const {
  const double L = scale_.length, stress = scale_.pressure();
  const MpmParams prm = mpm_params(b, m, L, net_gravity(gravity, b.density / fluid_density));
  const double mu0 = 2.0 * (b.c1 + (b.law == "neo_hookean" ? 0.0 : b.c2));
  const double k = (b.bulk_modulus > 0.0 ? b.bulk_modulus : 1000.0 * mu0) / stress;
  VolumeMaterial law = MooneyRivlin{b.c1 / stress, b.c2 / stress, k};
  if (b.law == "neo_hookean") law = NeoHookean{b.c1 / stress, k};
  const double spacing = b.point_spacing > 0.0 ? b.point_spacing / L : 0.5 * prm.h;
  const double rho = b.density / fluid_density;
  MaterialPoints pts = fill_volume(m, spacing, rho, b.center / L);
  const std::size_t first = add_surface_points(pts, m, 0.5 * spacing);
  for (std::size_t s = 0; s < pts.size(); ++s)
    pts.v[s] = (b.velocity + b.angular_velocity.cross(pts.x[s] * L - b.center)) / scale_.velocity;
  FreeMpmBody f{index, MpmSolver(std::move(pts), law, rho, prm), 0.0, 1.0, LoadRamp{}, first, m.triangles};
  return f;
}

// A rigid body in reference units (fluid density 1): mass and inertia of the enclosed solid at
// the density ratio, buoyancy from the enclosed volume, its initial velocity.
FreeRigidBody FlowBodies::free_body(const BodyConfig& b, int index, const SurfaceMesh& m, double fluid_density) const {
  const MassProperties props = solid_mass_properties(m, b.density / fluid_density);
  FreeRigidBody f{index, RigidBody(m, props), enclosed_volume(m.vertices, m.triangles), 0.0};
  for (const Vec3& x : m.vertices) f.size = std::max(f.size, (x - props.centre).norm());
  f.body.set_velocity(b.velocity / scale_.velocity, b.angular_velocity * scale_.time());
  return f;
}

void FlowBodies::update(FluidSolver& solver, double t) {
  if (!bodies_) return;
  bodies_->update(solver, t);
  record_update();
}

void FlowBodies::record_update() {
  const BodyUpdateStats& st = bodies_->stats();
  update_seconds_ += st.seconds;
  ++updates_;
  fresh_nodes_ += st.classification.fresh_nodes;
  fresh_forced_ += st.classification.fresh_forced;
}

StepReport FlowBodies::advance(FluidSolver& solver, double dt) {
  if (!coupled()) {
    if (moving_) update(solver, solver.time() + dt);
    return solver.step(dt);
  }
  record_coupling(mpm_ ? mpm_->step(solver, dt) : coupling_->step(solver, dt));
  // Without a contact model a free solid that comes within wall_gap spacings of the domain
  // boundary, or would in its next step at its present velocity, ends the run (coupling/wall_gap.hpp):
  // closer, the probes of its IB nodes facing the wall (up to one spacing to the node and two
  // beyond it) leave the fluid, and the ten Cate runs blew up at gaps of 2.0-2.4 spacings.
  // Membranes are left out: a capsule may sit next to a periodic face.
  std::vector<int> solids;
  for (int k = 0; coupling_ && k < coupling_->count(); ++k) solids.push_back(coupling_->body(k).ib_index);
  for (int k = 0; mpm_ && k < mpm_->count(); ++k)
    if (!mpm_->body(k).is_membrane()) solids.push_back(mpm_->body(k).ib_index);
  for (int b : solids) {
    if (!stop_reason_.empty()) break;
    const std::vector<Vec3>& x = bodies_->surfaces()[b].vertices;
    const bool deforming = bodies_->deforming(b);
    std::vector<Vec3> rigid_velocity;  // a deforming body carries its vertices' velocities
    if (!deforming) {
      rigid_velocity.reserve(x.size());
      for (const Vec3& p : x) rigid_velocity.push_back(bodies_->motions()[b].velocity_at(p));
    }
    const std::vector<Vec3>& velocity = deforming ? bodies_->vertex_motion(b).velocity : rigid_velocity;
    const Vec3 centre = bodies_->motions()[b].center * scale_.length;
    if (within_gap(swept_box(x, velocity, dt), domain_, wall_gap_))
      stop_reason_ = fmt::format(
          "stopped: body '{}' came within {:.3g} grid spacings (coupling.wall_gap) of the domain boundary, or "
          "would in its next step, at t = {:.6g} s (centre ({:.4g}, {:.4g}, {:.4g}) m; there is no contact model)",
          names_[b], wall_gap_ / h_near_, solver.time() * scale_.time(), centre[0], centre[1], centre[2]);
  }
  StepReport rep = last_coupling_.fluid;
  rep.pseudo_iterations = last_coupling_.pseudo_iterations;
  return rep;
}

void FlowBodies::record_coupling(const CouplingReport& r) {
  last_coupling_ = r;
  record_update();  // the last placement of the step, the one the bodies keep
  coupling_solves_ += r.iterations;
  ++coupling_steps_;
  coupling_unconverged_ += !r.converged;
  coupling_fluid_limited_ += r.fluid_limited;
}

std::vector<double> FlowBodies::checkpoint() const {
  if (mpm_) return mpm_->save();
  return coupling_ ? coupling_->save() : std::vector<double>{};
}

void FlowBodies::restore(const std::vector<double>& data, const fs::path& file) {
  if (mpm_ && !mpm_->restore(data))
    throw InputError(fmt::format("checkpoint '{}' does not hold the state of this case's {} MPM bodies", file.string(),
                                 mpm_->count()));
  if (coupling_ && !coupling_->restore(data))
    throw InputError(fmt::format("checkpoint '{}' does not hold the state of this case's {} rigid bodies",
                                 file.string(), coupling_->count()));
}

void FlowBodies::sample(const FluidSolver& solver) {
  if (!bodies_) return;
  sample_time_ = solver.time();
  balance_ = bodies_->momentum_wrenches(solver);
  traction_.clear();
  for (int b = 0; b < count(); ++b) traction_.push_back(bodies_->traction(solver, b));
}

std::vector<std::string> FlowBodies::columns() const {
  std::vector<std::string> c;
  for (const auto& n : names_)
    for (const char* q : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz", "fx_surface",
                          "fy_surface", "fz_surface", "tx_surface", "ty_surface", "tz_surface"})
      c.push_back(fmt::format("{}.{}", n, q));
  for (std::size_t b = 0; b < names_.size(); ++b)
    if (mpm_of_[b] >= 0) {
      for (const char* q : {"D", "angle_deg", "a1", "a2", "a3", "volume_change", "stretch"})
        c.push_back(fmt::format("{}.{}", names_[b], q));
      if (mpm_->body(mpm_of_[b]).is_membrane())
        for (const char* q : {"interior_pressure", "pressure_jump"}) c.push_back(fmt::format("{}.{}", names_[b], q));
    }
  if (coupled()) c.insert(c.end(), {"coupling_iterations", "coupling_change"});
  return c;
}

void FlowBodies::append_values(std::vector<double>& row) const {
  const double force = scale_.pressure() * scale_.length * scale_.length, torque = force * scale_.length;
  for (int b = 0; b < count(); ++b) {
    const RigidMotion& m = bodies_->motions()[b];
    const bool sampled = b < int(traction_.size());
    for (int d = 0; d < 3; ++d) row.push_back(m.center[d] * scale_.length);
    for (int d = 0; d < 3; ++d) row.push_back(m.velocity[d] * scale_.velocity);
    for (int d = 0; d < 3; ++d) row.push_back(m.angular_velocity[d] * scale_.velocity / scale_.length);
    for (int d = 0; d < 3; ++d) row.push_back(sampled ? balance_[b].force[d] * force : 0.0);
    for (int d = 0; d < 3; ++d) row.push_back(sampled ? balance_[b].torque[d] * torque : 0.0);
    for (int d = 0; d < 3; ++d) row.push_back(sampled ? traction_[b].force[d] * force : 0.0);
    for (int d = 0; d < 3; ++d) row.push_back(sampled ? traction_[b].torque[d] * torque : 0.0);
  }
  for (int b = 0; b < count(); ++b) {
    if (mpm_of_[b] < 0) continue;
    const int k = mpm_of_[b];
    const FreeMpmBody& m = mpm_->body(k);
    const SurfaceMesh& now = bodies_->surfaces()[b];
    const ShapeMeasures sh = shape_measures(now, deformation_normal_[b]);
    row.insert(row.end(),
               {sh.taylor, sh.inclination * 180.0 / M_PI, sh.semi_axes[0] * scale_.length,
                sh.semi_axes[1] * scale_.length, sh.semi_axes[2] * scale_.length,
                sh.volume / m.target_volume(sample_time_) - 1.0, mean_vertex_radius(now.vertices) / mean_radius_[b]});
    if (m.is_membrane())
      row.insert(row.end(), {mpm_->volume_pressure(k) * scale_.pressure(), mpm_->pressure_jump(k) * scale_.pressure()});
  }
  if (coupled()) row.insert(row.end(), {double(last_coupling_.iterations), last_coupling_.interface_change});
}

fs::path FlowBodies::surface_file(const fs::path& out, const std::string& name, long long step) {
  return out / "surfaces" / fmt::format("{}_{:06d}.vtp", name, step);
}

void FlowBodies::write_surfaces(const fs::path& out, long long step, double time_s, TimeSeries& series) const {
  for (int b = 0; b < count(); ++b) {
    const fs::path file = surface_file(out, names_[b], step);
    if (root_) {
      const SurfaceMesh& m = bodies_->surfaces()[b];
      const RigidMotion& mo = bodies_->motions()[b];
      const std::size_t nt = m.triangles.size();
      std::vector<double> x(3 * m.vertices.size()), vel(3 * m.vertices.size());
      const bool deforming = bodies_->deforming(b);
      for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        const Vec3 u =
            (deforming ? bodies_->vertex_motion(b).velocity[v] : mo.velocity_at(m.vertices[v])) * scale_.velocity;
        for (int d = 0; d < 3; ++d) x[3 * v + d] = m.vertices[v][d] * scale_.length, vel[3 * v + d] = u[d];
      }
      std::vector<double> p(nt, 0.0), t(3 * nt, 0.0), shear(3 * nt, 0.0);
      if (b < int(traction_.size()))
        for (std::size_t k = 0; k < nt; ++k) {
          const Vec3 n = triangle_normal(m.vertices, m.triangles[k]);
          const Vec3 tk = traction_[b].traction[k] * scale_.pressure();
          const double pk = traction_[b].pressure[k] * scale_.pressure();
          const Vec3 sk = tk + pk * n;  // the viscous part, tangential at a rigid wall
          p[k] = pk;
          for (int d = 0; d < 3; ++d) t[3 * k + d] = tk[d], shear[3 * k + d] = sk[d];
        }
      std::vector<Vec3> points(m.vertices.size());
      for (std::size_t v = 0; v < points.size(); ++v) points[v] = m.vertices[v] * scale_.length;
      fs::create_directories(file.parent_path());
      write_vtp(file, points, m.triangles, {{"velocity", {vel, 3}}},
                {{"pressure", {p, 1}}, {"traction", {t, 3}}, {"shear", {shear, 3}}});
    }
    series.add(time_s, file);
  }
}

Json FlowBodies::summary() const {
  Json list = Json::array();
  const double force = scale_.pressure() * scale_.length * scale_.length, torque = force * scale_.length;
  for (int b = 0; b < count(); ++b) {
    Json j = Json::object();
    j["name"] = names_[b];
    j["shape"] = shapes_[b];
    j["triangles"] = (double)bodies_->surfaces()[b].triangles.size();
    if (b < int(traction_.size())) {
      const SurfaceTraction& tr = traction_[b];
      const Wrench& w = balance_[b];
      j["force_N"] = Json::Array{w.force[0] * force, w.force[1] * force, w.force[2] * force};
      j["torque_Nm"] = Json::Array{w.torque[0] * torque, w.torque[1] * torque, w.torque[2] * torque};
      j["force_surface_N"] = Json::Array{tr.force[0] * force, tr.force[1] * force, tr.force[2] * force};
      j["torque_surface_Nm"] = Json::Array{tr.torque[0] * torque, tr.torque[1] * torque, tr.torque[2] * torque};
    }
    if (mpm_of_[b] >= 0) {
      const ShapeMeasures sh = shape_measures(bodies_->surfaces()[b], deformation_normal_[b]);
      j["taylor_D"] = sh.taylor;
      j["inclination_deg"] = sh.inclination * 180.0 / M_PI;
      j["aspect_ratio"] = sh.aspect_ratio();
      j["volume_change"] = sh.volume / mpm_->body(mpm_of_[b]).volume - 1.0;
    }
    list.push_back(j);
  }
  Json s = Json::object();
  s["bodies"] = list;
  const ClassificationStats c = bodies_ ? bodies_->stats().classification : ClassificationStats{};
  s["ib_nodes"] = (double)c.ib_nodes;
  s["solid_nodes"] = (double)c.solid_nodes;
  s["ib_updates"] = (double)updates_;
  s["ib_update_wall_s"] = update_seconds_;
  s["fresh_nodes"] = (double)fresh_nodes_;
  s["fresh_forced"] = (double)fresh_forced_;
  s["volume_flux_correction"] = flux_correction_;
  if (coupled()) {
    Json cj = Json::object();
    cj["steps"] = (double)coupling_steps_;
    cj["fluid_solves"] = (double)coupling_solves_;
    cj["fluid_solves_per_step"] = coupling_steps_ > 0 ? double(coupling_solves_) / double(coupling_steps_) : 0.0;
    cj["unconverged_steps"] = (double)coupling_unconverged_;
    cj["fluid_limited_steps"] = (double)coupling_fluid_limited_;
    s["coupling"] = cj;
  }
  Json notes = Json::array();
  for (const auto& n : notes_) notes.push_back(n);
  s["notes"] = notes;
  return s;
}

}  // namespace hibmpm
