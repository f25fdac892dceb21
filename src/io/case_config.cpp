#include "io/case_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <algorithm>
#include <cctype>

#include "io/case_schema.hpp"
#include "util/errors.hpp"
#include "util/expression.hpp"

namespace hibmpm {

namespace {

Stretching::Kind stretch_kind(const std::string& s) {
  if (s == "both_ends") return Stretching::Kind::both_ends;
  if (s == "low_end") return Stretching::Kind::low_end;
  if (s == "high_end") return Stretching::Kind::high_end;
  if (s == "point") return Stretching::Kind::point;
  if (s == "band") return Stretching::Kind::band;
  return Stretching::Kind::none;
}

FaceCondition read_condition(const CaseFile& f, const std::string& at) {
  FaceCondition c;
  c.kind = face_kind_from_string(f.string(at + ".kind"));
  c.velocity = f.vec3(at + ".velocity");
  c.parabolic = f.string(at + ".profile") == "parabolic";
  c.pressure = f.number(at + ".pressure");
  return c;
}

// Problems across keys, reported together like the schema's.
struct Checks {
  std::string text;
  void fail(const std::string& where, const std::string& what) { text += where + what + "\n"; }
  void raise() {
    if (text.empty()) return;
    text.pop_back();
    throw InputError(text);
  }
};

void check_face(Checks& ck, const CaseFile& f, const std::string& at, const FaceCondition& c, int face) {
  const int axis = face / 2;
  const double outward = face % 2 == 0 ? -1.0 : 1.0;
  const double vn = c.velocity[axis] * outward;
  if ((c.kind == FaceKind::moving_wall || c.kind == FaceKind::slip) && c.velocity[axis] != 0.0)
    ck.fail(f.where(at + ".velocity"),
            fmt::format("'{}.velocity' has a component normal to the face ({} m/s): a wall cannot move through "
                        "itself; use kind = \"inflow\" for flow through the face",
                        at, c.velocity[axis]));
  if (c.kind == FaceKind::inflow && vn >= 0.0)
    ck.fail(f.where(at + ".velocity"),
            fmt::format("'{}' is an inflow but its velocity {} m/s along the face normal does not point into "
                        "the domain",
                        at, c.velocity[axis]));
  if (c.kind == FaceKind::wall && c.velocity.squaredNorm() > 0.0)
    ck.fail(f.where(at + ".velocity"),
            fmt::format("'{}' is a fixed wall but has a velocity; use kind = \"moving_wall\"", at));
}

void read_output(const CaseFile& f, CaseConfig& c) {
  c.output.dir = f.string("output.dir").empty() ? std::filesystem::path("out") / c.name
                                                : std::filesystem::path(f.string("output.dir"));
  c.output.field_every = int(f.integer("output.field_every"));
  c.output.csv_every = int(f.integer("output.csv_every"));
  c.output.checkpoint_every = int(f.integer("output.checkpoint_every"));
  c.output.metrics = f.boolean("output.metrics");
  c.output.pseudo_history = f.boolean("output.pseudo_history");
  c.output.coupling_history = f.boolean("output.coupling_history");
}

void read_bodies(Checks& ck, const CaseFile& f, CaseConfig& c) {
  c.body_count = f.count("body");
  for (std::size_t i = 0; i < c.body_count; ++i) {
    const std::string at = fmt::format("body[{}]", i);
    BodyConfig b;
    b.name = f.string(at + ".name");
    b.shape = f.string(at + ".shape");
    b.model = f.string(at + ".model");
    if (!f.string(at + ".file").empty()) b.file = std::filesystem::absolute(f.base_dir() / f.string(at + ".file"));
    b.triangles = int(f.integer(at + ".triangles"));
    b.radius = f.number(at + ".radius");
    b.radii = f.vec3(at + ".radii");
    b.size = f.vec3(at + ".size");
    b.length = f.number(at + ".length");
    b.scale = f.number(at + ".scale");
    b.center = f.vec3(at + ".center");
    b.rotation_deg = f.vec3(at + ".rotation");
    b.velocity = f.vec3(at + ".velocity");
    b.angular_velocity = f.vec3(at + ".angular_velocity");
    b.two_sided = f.boolean(at + ".two_sided");
    b.start_with_flow = f.boolean(at + ".start_with_flow");
    b.deformation_normal = int(f.string(at + ".deformation_normal")[0] - 'x');
    for (auto [key, out] : {std::pair{".velocity_function", &b.velocity_function},
                            std::pair{".angular_velocity_function", &b.angular_velocity_function}}) {
      const auto texts = f.strings(at + key);
      for (int d = 0; d < 3; ++d) {
        (*out)[d] = texts[d];
        if (texts[d].empty()) continue;
        try {
          Expression::parse(texts[d]);
        } catch (const ExpressionError& e) {
          ck.fail(f.where(at + key), fmt::format("'{}{}'[{}] = \"{}\": {}", at, key, d, texts[d], e.what()));
        }
      }
    }
    b.density = f.number(at + ".density");
    b.law = f.string(at + ".material.law");
    b.membrane_model = f.string(at + ".material.membrane_model");
    b.c1 = f.number(at + ".material.c1");
    b.c2 = f.number(at + ".material.c2");
    b.bulk_modulus = f.number(at + ".material.bulk_modulus");
    b.thickness = f.number(at + ".material.thickness");
    b.surface_modulus = f.number(at + ".material.surface_modulus");
    b.cell_size = f.number(at + ".mpm.cell_size");
    b.point_spacing = f.number(at + ".mpm.point_spacing");
    b.flip_ratio = f.number(at + ".mpm.flip_ratio");
    b.cfl = f.number(at + ".mpm.cfl");
    b.damping = f.number(at + ".mpm.damping");
    b.subcycling = f.boolean(at + ".mpm.subcycling");
    b.pressure = f.number(at + ".load.pressure");
    b.ramp_time = f.number(at + ".load.ramp_time");
    b.ramp_onset = f.number(at + ".load.ramp_onset");
    if (b.ramp_onset > b.ramp_time)
      ck.fail(f.where(at + ".load.ramp_onset"),
              fmt::format("'{}.load.ramp_onset' = {} s is longer than '{}.load.ramp_time' = {} s: the rate rises "
                          "over the onset inside the ramp",
                          at, b.ramp_onset, at, b.ramp_time));
    b.volume_stretch = f.number(at + ".load.volume_stretch");
    for (std::size_t j = 0; j < i; ++j)
      if (c.bodies[j].name == b.name)
        ck.fail(f.where(at + ".name"), fmt::format("'{}.name' = \"{}\" is already used by body[{}]", at, b.name, j));
    if (b.shape == "mesh" && b.file.empty())
      ck.fail(f.where(at + ".shape"),
              fmt::format("'{}.shape' = \"mesh\" needs '{}.file', the STL or OBJ surface", at, at));
    if (b.shape == "mesh" && !b.file.empty() && !std::filesystem::exists(b.file))
      ck.fail(f.where(at + ".file"), fmt::format("surface file '{}' does not exist", b.file.string()));
    if (b.model == "fixed" && b.moving())
      ck.fail(f.where(at + ".model"), fmt::format("'{}' is fixed but has a velocity, angular velocity or velocity "
                                                  "function; use model = \"prescribed\"",
                                                  at));
    if (!c.solid_only) {  // what a flow run can do with a body so far
      if (b.model == "mpm_solid" && b.two_sided)
        ck.fail(
            f.where(at + ".two_sided"),
            fmt::format("'{}.two_sided' = true: an \"mpm_solid\" body is solid inside, with fluid on one side", at));
      if ((b.model == "mpm_solid" || b.model == "rigid") && !(b.density > 0.0))
        ck.fail(f.where(at + ".density"),
                fmt::format("'{}.density' must be positive for a {} body (its mass and inertia)", at,
                            b.model == "rigid" ? "rigid" : "\"mpm_solid\""));
      if (b.model == "mpm_solid" && !(b.c1 > 0.0))
        ck.fail(f.where(at + ".material.c1"),
                fmt::format("'{}.material.c1' must be positive for an \"mpm_solid\" body (its shear modulus is "
                            "2 (c1 + c2))",
                            at));
      for (std::size_t j = 0; j < i; ++j)
        if ((b.model == "rigid" && c.bodies[j].model == "mpm_solid") ||
            (b.model == "mpm_solid" && c.bodies[j].model == "rigid"))
          ck.fail(f.where(at + ".model"),
                  fmt::format("'{}.model' = \"{}\" but body[{}] is \"{}\": rigid and MPM bodies do not share a "
                              "run so far (one coupling per run)",
                              at, b.model, j, c.bodies[j].model));
      if (b.model == "membrane" && !b.two_sided)
        ck.fail(
            f.where(at + ".two_sided"),
            fmt::format("'{}' is a membrane in a flow: it has fluid on both sides; set '{}.two_sided' = true", at, at));
      if (b.pressure != 0.0)
        ck.fail(f.where(at + ".load.pressure"),
                fmt::format("'{}.load.pressure': in a flow the pressure inside a body follows from the fluid (the "
                            "fluid inside a membrane is incompressible); inflate a membrane with "
                            "'{}.load.volume_stretch'",
                            at, at));
      if (b.volume_stretch != 1.0 && b.model != "membrane")
        ck.fail(f.where(at + ".load.volume_stretch"),
                fmt::format("'{}.load.volume_stretch' inflates a membrane; '{}' is \"{}\"", at, at, b.model));
      if (b.volume_stretch != 1.0 && !(b.ramp_time > 0.0))
        ck.fail(f.where(at + ".load.ramp_time"),
                fmt::format("'{}.load.volume_stretch' needs '{}.load.ramp_time' > 0: the fluid inside is pumped in "
                            "over that time",
                            at, at));
      if (b.model == "rigid" && (b.velocity_function != std::array<std::string, 3>{} ||
                                 b.angular_velocity_function != std::array<std::string, 3>{}))
        ck.fail(f.where(at + ".velocity_function"),
                fmt::format("'{}' is rigid: its motion follows from the forces; time functions need model = "
                            "\"prescribed\"",
                            at));
      if (b.two_sided && b.model == "rigid")
        ck.fail(f.where(at + ".two_sided"),
                fmt::format("'{}.two_sided' = true: a free rigid shell would carry the fluid inside it, which "
                            "the rigid-body coupling does not count; two-sided bodies are \"fixed\", "
                            "\"prescribed\" or \"membrane\" so far",
                            at));
      if (i > 0 && b.two_sided != c.bodies[0].two_sided)
        ck.fail(f.where(at + ".two_sided"),
                fmt::format("'{}.two_sided' = {} but 'body[0].two_sided' = {}: the bodies of a run are all one-sided "
                            "or all two-sided",
                            at, b.two_sided, c.bodies[0].two_sided));
    }
    if (c.solid_only) {  // what the solid-only path can run
      if (b.model != "membrane")
        ck.fail(f.where(at + ".model"), fmt::format("'{}.model' = \"{}\": a solid-only run supports \"membrane\" "
                                                    "bodies so far",
                                                    at, b.model));
      if (b.shape != "sphere")
        ck.fail(f.where(at + ".shape"), fmt::format("'{}.shape' = \"{}\": a solid-only run supports \"sphere\" so "
                                                    "far",
                                                    at, b.shape));
      if (b.volume_stretch != 1.0)
        ck.fail(f.where(at + ".load.volume_stretch"),
                fmt::format("'{}.load.volume_stretch' inflates a membrane in a flow by pumping fluid into it; a "
                            "solid-only run is inflated by '{}.load.pressure'",
                            at, at));
    }
    if (b.model == "membrane") {
      if (!(b.density > 0.0))
        ck.fail(f.where(at + ".density"), fmt::format("'{}.density' must be positive for a membrane (its mass is "
                                                      "density x thickness per area)",
                                                      at));
      if (!(b.thickness > 0.0))
        ck.fail(f.where(at + ".material.thickness"),
                fmt::format("'{}.material.thickness' must be positive for a membrane", at));
      if (b.law == "neo_hookean" && !(b.surface_modulus > 0.0))
        ck.fail(f.where(at + ".material.surface_modulus"),
                fmt::format("'{}.material.surface_modulus' must be positive for a neo-Hookean membrane", at));
      if (b.law == "mooney_rivlin" && !(b.c1 + b.c2 > 0.0))
        ck.fail(f.where(at + ".material.c1"),
                fmt::format("'{}.material.c1' + 'c2' must be positive for a Mooney-Rivlin membrane", at));
      if (b.law == "neo_hookean" && b.membrane_model == "edge")
        ck.fail(f.where(at + ".material.membrane_model"),
                fmt::format("'{}.material.membrane_model' = \"edge\" needs law = \"mooney_rivlin\"", at));
    }
    c.bodies.push_back(b);
  }
  const bool coupled =
      std::any_of(c.bodies.begin(), c.bodies.end(), [](const BodyConfig& b) { return b.coupled(); });
  if (f.boolean("output.coupling_history") && (c.solid_only || !coupled))
    ck.fail(f.where("output.coupling_history"),
            "'output.coupling_history' = true, but no body of this flow is moved by the coupling (body[].model "
            "\"rigid\", \"mpm_solid\" or \"membrane\"): there is no coupling history to write");
}

}  // namespace

bool BodyConfig::moving() const {
  const auto any = [](const std::array<std::string, 3>& f) {
    return std::any_of(f.begin(), f.end(), [](const std::string& e) { return !e.empty(); });
  };
  return coupled() || velocity.norm() > 0.0 ||
         angular_velocity.norm() > 0.0 || any(velocity_function) || any(angular_velocity_function);
}

FaceKind face_kind_from_string(const std::string& s) {
  static const std::pair<const char*, FaceKind> table[] = {
      {"wall", FaceKind::wall},         {"moving_wall", FaceKind::moving_wall}, {"inflow", FaceKind::inflow},
      {"outflow", FaceKind::outflow},   {"convective", FaceKind::convective},   {"slip", FaceKind::slip},
      {"periodic", FaceKind::periodic}};
  for (const auto& [name, k] : table)
    if (s == name) return k;
  throw InputError(fmt::format("unknown boundary kind '{}'", s));
}

const char* to_string(FaceKind k) {
  switch (k) {
    case FaceKind::wall: return "wall";
    case FaceKind::moving_wall: return "moving_wall";
    case FaceKind::inflow: return "inflow";
    case FaceKind::outflow: return "outflow";
    case FaceKind::convective: return "convective";
    case FaceKind::slip: return "slip";
    case FaceKind::periodic: return "periodic";
  }
  return "?";
}

CaseConfig build_case_config(const CaseFile& f) {
  Checks ck;
  CaseConfig c;
  c.case_file = f.file();
  c.name = f.string("case.name");
  const bool name_ok = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
  if (!name_ok || c.name == "." || c.name == "..")
    ck.fail(f.where("case.name"), fmt::format("'case.name' = \"{}\" must use only letters, digits, '_', '-', '.' "
                                              "(it names the output folder)",
                                              c.name));
  c.description = f.string("case.description");

  c.solid_only = !f.has("grid") && !f.has("fluid");
  if (f.has("grid") != f.has("fluid"))
    ck.fail(f.where(f.has("grid") ? "grid" : "fluid"),
            "[grid] and [fluid] go together: give both for a flow, or neither for a solid-only run of the bodies");
  if (f.has("grid") != f.has("fluid")) ck.raise();  // the rest would read the missing section
  if (c.solid_only && f.count("body") == 0)
    ck.fail(f.where("case.name"), "the case has no [grid] and [fluid], so it is solid-only, but it has no [[body]] to "
                                  "run");
  read_bodies(ck, f, c);
  if (c.solid_only) {
    c.time = {f.boolean("time.steady"), f.number("time.dt"), f.number("time.end"), f.integer("time.max_steps")};
    if (c.time.steady) ck.fail(f.where("time.steady"), "a solid-only run is unsteady: set 'time.steady' = false");
    if (c.time.dt > c.time.end)
      ck.fail(f.where("time.dt"), fmt::format("'time.dt' ({} s) exceeds 'time.end' ({} s)", c.time.dt, c.time.end));
    read_output(f, c);
    ck.raise();
    return c;
  }

  // Grid.
  GridConfig& g = c.grid;
  g.type = f.string("grid.type");
  g.nodes = f.int3("grid.nodes");
  g.lo = f.vec3("grid.lo");
  g.hi = f.vec3("grid.hi");
  const auto kinds = f.strings("grid.stretch");
  const Vec3 strength = f.vec3("grid.stretch_strength"), focus = f.vec3("grid.stretch_focus");
  const Vec3 band_lo = f.vec3("grid.stretch_band_lo"), band_hi = f.vec3("grid.stretch_band_hi");
  for (int d = 0; d < 3; ++d) {
    g.stretch[d] = {stretch_kind(kinds[d]), strength[d], focus[d], band_lo[d], band_hi[d]};
    if (g.stretch[d].kind == Stretching::Kind::band && !(band_hi[d] > band_lo[d]))
      ck.fail(f.where("grid.stretch_band_hi"),
              fmt::format("'grid.stretch_band_hi' must exceed 'grid.stretch_band_lo' on a `band` axis (axis {}: {} "
                          "<= {})",
                          d, band_hi[d], band_lo[d]));
  }
  g.r_inner = f.number("grid.r_inner");
  g.r_outer = f.number("grid.r_outer");
  g.format = f.string("grid.format");
  g.scale = f.number("grid.scale");
  g.period = f.vec3("grid.period");
  g.ranks = f.int3("grid.ranks");
  if (!f.string("grid.file").empty()) g.file = std::filesystem::absolute(f.base_dir() / f.string("grid.file"));
  if (g.type == "cartesian") {
    for (int d = 0; d < 3; ++d)
      if (!(g.hi[d] > g.lo[d]))
        ck.fail(f.where("grid.hi"), fmt::format("'grid.hi' must exceed 'grid.lo' in every direction (axis {}: {} "
                                                "<= {})",
                                                d, g.hi[d], g.lo[d]));
  } else if (g.type == "annulus") {
    if (!(g.r_outer > g.r_inner))
      ck.fail(f.where("grid.r_outer"), fmt::format("'grid.r_outer' ({}) must exceed 'grid.r_inner' ({})",
                                                   g.r_outer, g.r_inner));
    if (!(g.hi[2] > g.lo[2]))
      ck.fail(f.where("grid.hi"), "'grid.hi[2]' must exceed 'grid.lo[2]' (the axial extent of the annulus)");
  } else if (g.type == "plot3d") {
    if (g.file.empty())
      ck.fail(f.where("grid.type"), "grid.type = \"plot3d\" needs 'grid.file', the Plot3D grid to read");
    else if (!std::filesystem::exists(g.file))
      ck.fail(f.where("grid.file"), fmt::format("grid file '{}' does not exist", g.file.string()));
  }

  // Boundaries: kinds, patches, periodic pairs.
  for (int face = 0; face < 6; ++face) {
    const std::string at = "boundary." + face_names()[face];
    FaceConfig& fc = c.faces[face];
    fc.condition = read_condition(f, at);
    check_face(ck, f, at, fc.condition, face);
    for (std::size_t p = 0; p < f.count(at + ".patch"); ++p) {
      const std::string pat = fmt::format("{}.patch[{}]", at, p);
      BoundaryPatch bp{f.vec3(pat + ".lo"), f.vec3(pat + ".hi"), read_condition(f, pat)};
      if (fc.condition.kind == FaceKind::periodic)
        ck.fail(f.where(pat + ".kind"), fmt::format("'{}' is periodic and cannot have patches", at));
      for (int d = 0; d < 3; ++d)
        if (bp.hi[d] < bp.lo[d])
          ck.fail(f.where(pat + ".hi"), fmt::format("'{}.hi' must not be below '{}.lo'", pat, pat));
      check_face(ck, f, pat, bp.condition, face);
      fc.patches.push_back(bp);
    }
  }
  for (int d = 0; d < 3; ++d) {
    const bool lo = c.faces[2 * d].condition.kind == FaceKind::periodic;
    const bool hi = c.faces[2 * d + 1].condition.kind == FaceKind::periodic;
    if (lo != hi) {
      const std::string one = "boundary." + face_names()[lo ? 2 * d : 2 * d + 1];
      const std::string other = "boundary." + face_names()[lo ? 2 * d + 1 : 2 * d];
      ck.fail(f.where(one + ".kind"), fmt::format("'{}' is periodic but '{}' is not: periodic faces come in pairs",
                                                  one, other));
    }
    g.periodic[d] = lo && hi;
  }
  if (g.type == "annulus" && !g.periodic[1])
    ck.fail(f.where("grid.type"), "an annulus grid closes on itself in j: set boundary.ymin.kind and "
                                  "boundary.ymax.kind to \"periodic\"");
  if (g.type == "annulus" && g.periodic[0])
    ck.fail(f.where("boundary.xmin.kind"), "the radial direction (i) of an annulus grid cannot be periodic");

  // Fluid, solver, time.
  c.fluid = {f.number("fluid.density"),
             f.number("fluid.viscosity"),
             f.vec3("fluid.gravity"),
             f.vec3("fluid.body_force"),
             f.number("fluid.reference_length"),
             f.number("fluid.reference_velocity"),
             f.string("fluid.initial") == "wall_shear"};
  if (c.fluid.initial_wall_shear && c.shear_axis() < 0)
    ck.fail(f.where("fluid.initial"),
            "fluid.initial = \"wall_shear\" needs two facing boundaries of kind "
            "\"moving_wall\" (e.g. boundary.ymin and boundary.ymax)");
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const BodyConfig& b = c.bodies[i];
    const std::string at = fmt::format("body[{}]", i);
    if (!b.start_with_flow) continue;
    if (b.model != "membrane" && b.model != "mpm_solid")
      ck.fail(f.where(at + ".start_with_flow"),
              fmt::format("'{}.start_with_flow' sets the velocity of an MPM body's points; '{}' is \"{}\"", at, at,
                          b.model));
    else if (!c.fluid.initial_wall_shear)
      ck.fail(f.where(at + ".start_with_flow"),
              fmt::format("'{}.start_with_flow' needs an initial flow: fluid.initial = \"wall_shear\"", at));
  }
  SolverConfig& s = c.solver;
  s.pseudo_scheme = f.string("solver.pseudo_scheme");
  s.time_scheme = f.string("solver.time_scheme");
  s.beta = f.number("solver.beta");
  s.cfl = f.number("solver.cfl");
  s.vnn = f.number("solver.vnn");
  s.dissipation = f.number("solver.dissipation");
  s.momentum_dissipation = f.number("solver.momentum_dissipation");
  s.residual_smoothing = f.boolean("solver.residual_smoothing");
  s.smoothing_fallback_cfl = f.number("solver.smoothing_fallback_cfl");
  s.multigrid_levels = int(f.integer("solver.multigrid_levels"));
  s.multigrid_cycle = f.string("solver.multigrid_cycle");
  s.multigrid_freeze_gaps = f.boolean("solver.multigrid_freeze_gaps");
  s.multigrid_coarsest_iterations = int(f.integer("solver.multigrid_coarsest_iterations"));
  s.multigrid_coarsest_cfl = f.number("solver.multigrid_coarsest_cfl");
  s.max_pseudo_iterations = int(f.integer("solver.max_pseudo_iterations"));
  s.rel_tol = f.number("solver.rel_tol");
  s.abs_tol = f.number("solver.abs_tol");
  s.div_tol = f.number("solver.div_tol");
  s.update_tol = f.number("solver.update_tol");
  c.time = {f.boolean("time.steady"), f.number("time.dt"), f.number("time.end"), f.integer("time.max_steps")};
  if (!c.time.steady && c.time.dt > c.time.end)
    ck.fail(f.where("time.dt"), fmt::format("'time.dt' ({} s) exceeds 'time.end' ({} s)", c.time.dt, c.time.end));
  c.ib = {f.string("immersed_boundary.profile"),          f.boolean("immersed_boundary.viscous_pressure"),
          f.boolean("immersed_boundary.all_fluid_probe"), f.number("immersed_boundary.search_radius"),
          f.number("immersed_boundary.traction_probe"),   f.string("immersed_boundary.volume_flux_correction")};
  c.coupling = {f.string("coupling.scheme"),         f.number("coupling.tolerance"),
                f.number("coupling.relaxation"),     int(f.integer("coupling.max_iterations")),
                f.boolean("coupling.aitken"),        f.boolean("coupling.predictor"),
                f.number("coupling.wall_gap"),       f.string("coupling.membrane_load"),
                f.boolean("coupling.quasi_newton"),  f.boolean("coupling.reuse_relaxation"),
                f.boolean("coupling.fluid_limited"), f.number("coupling.first_solve_tolerance_factor")};
  for (std::size_t b = 0; b < c.bodies.size(); ++b)
    if (c.time.steady && c.bodies[b].moving())
      ck.fail(f.where(fmt::format("body[{}].model", b)),
              fmt::format("body[{}] moves but 'time.steady' = true: a moving body needs an unsteady run", b));

  read_output(f, c);

  for (std::size_t m = 0; m < f.count("monitor"); ++m) {
    const std::string at = fmt::format("monitor[{}]", m);
    c.monitors.push_back({f.string(at + ".name"), f.vec3(at + ".position"), f.strings(at + ".quantities")});
  }
  ck.raise();
  return c;
}

}  // namespace hibmpm
