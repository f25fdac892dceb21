#include "io/case_schema.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace hibmpm {

namespace {

using T = KeyType;

KeySpec key(std::string path, T type, std::string unit, std::optional<std::string> def, std::string doc) {
  return KeySpec{std::move(path), type, std::move(unit), std::move(def), std::move(doc)};
}
KeySpec key(std::string path, T type, std::string unit, DerivedDefault def, std::string doc) {
  KeySpec k{std::move(path), type, std::move(unit), std::nullopt, std::move(doc)};
  k.derived = std::move(def);
  return k;
}
KeySpec positive(KeySpec k) {
  k.min = 0.0;
  k.min_exclusive = true;
  return k;
}
KeySpec at_least(KeySpec k, double lo) {
  k.min = lo;
  return k;
}
KeySpec between(KeySpec k, double lo, double hi) {
  k.min = lo;
  k.max = hi;
  return k;
}
KeySpec one_of(KeySpec k, std::vector<std::string> c) {
  k.choices = std::move(c);
  return k;
}
KeySpec sized(KeySpec k, int n) {
  k.length = n;
  return k;
}

const std::vector<std::string> kBoundaryKinds = {"wall", "moving_wall", "inflow", "outflow", "convective", "slip",
                                                  "periodic"};

std::vector<KeySpec> build_keys() {
  std::vector<KeySpec> k;
  // [case]
  k.push_back(key("case.name", T::string, "-", std::nullopt,
                  "Name of the run: letters, digits, `_`, `-`, `.`; the default output folder is `out/<name>/`."));
  k.push_back(key("case.description", T::string, "-", "\"\"", "Free text copied into summary.json."));

  // [grid]
  k.push_back(one_of(key("grid.type", T::string, "-", "\"cartesian\"",
                         "Grid generator: `cartesian` box (uniform or stretched per axis), `annulus` (i radial, j "
                         "azimuthal and periodic, k axial), `plot3d` (read from `grid.file`)."),
                     {"cartesian", "annulus", "plot3d"}));
  k.push_back(sized(at_least(key("grid.nodes", T::integer_array, "-", std::nullopt,
                                 "Nodes per index direction [ni, nj, nk]; for `plot3d` it must match the file."),
                             3),
                    3));
  k.push_back(sized(key("grid.lo", T::number_array, "m", "[0.0, 0.0, 0.0]",
                        "Lower corner of the `cartesian` box; `annulus` uses lo[2] as the start of the axis."),
                    3));
  k.push_back(sized(key("grid.hi", T::number_array, "m", "[1.0, 1.0, 1.0]",
                        "Upper corner of the `cartesian` box; `annulus` uses hi[2] as the end of the axis. On a "
                        "periodic axis hi - lo is the period and node N coincides with node 0."),
                    3));
  k.push_back(sized(one_of(key("grid.stretch", T::string_array, "-", "[\"none\", \"none\", \"none\"]",
                               "Node clustering per index direction: `none`, `both_ends` (tanh, toward both "
                               "walls), `low_end`, `high_end`, `point` (Roberts, toward `stretch_focus`), `band` "
                               "(uniform on [`stretch_band_lo`, `stretch_band_hi`], growing about linearly "
                               "outside: the box around a body)."),
                           {"none", "both_ends", "low_end", "high_end", "point", "band"}),
                    3));
  k.push_back(sized(at_least(key("grid.stretch_strength", T::number_array, "-", "[2.0, 2.0, 2.0]",
                                 "Clustering parameter beta per direction (0 = uniform, 2 = moderate, 4 = strong)."),
                             0.0),
                    3));
  k.push_back(sized(between(key("grid.stretch_focus", T::number_array, "-", "[0.5, 0.5, 0.5]",
                                "Clustering point of `point` stretching as a fraction of the axis."),
                            0.0, 1.0),
                    3));
  k.push_back(sized(between(key("grid.stretch_band_lo", T::number_array, "-", "[0.4, 0.4, 0.4]",
                                "Start of the uniform band of `band` stretching as a fraction of the axis; outside "
                                "it the spacing grows as sqrt(1 + (beta d)^2), d the distance from the band in "
                                "fractions of the axis."),
                            0.0, 1.0),
                    3));
  k.push_back(sized(between(key("grid.stretch_band_hi", T::number_array, "-", "[0.6, 0.6, 0.6]",
                                "End of the uniform band of `band` stretching (fraction of the axis, above "
                                "`stretch_band_lo`)."),
                            0.0, 1.0),
                    3));
  k.push_back(positive(key("grid.r_inner", T::number, "m", "0.5", "Inner radius of the `annulus` grid.")));
  k.push_back(positive(key("grid.r_outer", T::number, "m", "1.0", "Outer radius of the `annulus` grid.")));
  k.push_back(key("grid.file", T::string, "-", "\"\"",
                  "Plot3D grid file (single block, whole or multi-grid header), relative to the case file."));
  k.push_back(one_of(key("grid.format", T::string, "-", "\"auto\"",
                         "Plot3D encoding: `ascii`, `binary` (Fortran unformatted records or raw stream, either "
                         "byte order, 32- or 64-bit reals), or `auto` to detect."),
                     {"auto", "ascii", "binary"}));
  k.push_back(positive(key("grid.scale", T::number, "-", "1.0", "Factor applied to Plot3D coordinates to get metres.")));
  k.push_back(sized(at_least(key("grid.period", T::number_array, "m", "[0.0, 0.0, 0.0]",
                                 "Plot3D grids: translation across the seam of each periodic index direction, "
                                 "along that axis; 0 where the grid closes on itself (O-grids)."),
                             0.0),
                    3));
  k.push_back(sized(at_least(key("grid.ranks", T::integer_array, "-", "[0, 0, 0]",
                                 "MPI ranks per direction; 0 lets PETSc choose. The product must equal the rank "
                                 "count where all three are given."),
                             0),
                    3));

  // [fluid]
  k.push_back(positive(key("fluid.density", T::number, "kg/m^3", std::nullopt, "Fluid density rho_f.")));
  k.push_back(positive(key("fluid.viscosity", T::number, "Pa s", std::nullopt, "Dynamic viscosity mu.")));
  k.push_back(sized(key("fluid.gravity", T::number_array, "m/s^2", "[0.0, 0.0, 0.0]",
                        "Gravitational acceleration. The fluid solves for the dynamic pressure (hydrostatics "
                        "removed); bodies feel their net weight (rho_s - rho_f) g V."),
                    3));
  k.push_back(sized(key("fluid.body_force", T::number_array, "m/s^2", "[0.0, 0.0, 0.0]",
                        "Force per unit mass on the fluid, e.g. the mean pressure gradient -dp/dx / rho that "
                        "drives a periodic channel."),
                    3));
  k.push_back(one_of(key("fluid.initial", T::string, "-", "\"rest\"",
                         "Initial velocity: `rest`, or `wall_shear`, the linear profile between the two moving "
                         "walls facing each other (the steady Couette flow they drive; the capsule cases)."),
                     {"rest", "wall_shear"}));
  k.push_back(at_least(key("fluid.reference_length", T::number, "m", "0.0",
                           "Length scale of the internal non-dimensionalisation; 0 = the first body's diameter, else "
                           "the smallest domain extent."),
                       0.0));
  k.push_back(
      at_least(key("fluid.reference_velocity", T::number, "m/s", "0.0",
                   "Velocity scale of the internal non-dimensionalisation; 0 = the largest boundary or body speed, "
                   "else the viscous speed mu / (rho L)."),
               0.0));

  // [solver]
  k.push_back(one_of(key("solver.pseudo_scheme", T::string, "-", "\"rk4\"",
                         "Pseudo-time iteration: `rk4`, the paper's four-stage Runge-Kutta with local pseudo steps."),
                     {"rk4"}));
  k.push_back(positive(key("solver.beta", T::number, "-", "2.0",
                           "Artificial compressibility beta (Chorin form dp/dtau + beta div v = 0), in reference "
                           "units.")));
  k.push_back(positive(key("solver.cfl", T::number, "-", DerivedDefault{"solver.residual_smoothing", "4.0", "2.8"},
                           "Pseudo-time CFL number on the artificial-compressibility wave speed (up to 2.8, the four "
                           "stages' limit, without residual smoothing; up to 6 with it).")));
  k.push_back(positive(key("solver.vnn", T::number, "-", "0.5", "Von Neumann number of the viscous pseudo-time limit.")));
  k.push_back(between(key("solver.dissipation", T::number, "-", "0.03",
                          "Fourth-difference artificial dissipation epsilon_4 in the continuity equation (against "
                          "odd-even pressure decoupling)."),
                      0.0, 0.25));
  k.push_back(between(key("solver.momentum_dissipation", T::number, "-", "0.0",
                          "Fourth-difference dissipation epsilon_4 in the momentum equations."),
                      0.0, 0.25));
  k.push_back(key("solver.residual_smoothing", T::boolean, "-", DerivedDefault{"time.steady", "true", "false"},
                  "Implicit residual smoothing (the unfactored operator, solved by Jacobi sweeps). It pays in "
                  "steady convection-dominated flow, which needs it; in the dual-time steps of unsteady runs it "
                  "cost more than it saved (docs/performance.md), hence the default."));
  k.push_back(at_least(key("solver.smoothing_fallback_cfl", T::number, "-", "4.0",
                           "With residual_smoothing = false in an unsteady run: the first physical step whose "
                           "pseudo iteration blows up, or ends unconverged with its residual grown to 10 times its "
                           "smallest, is redone from its start with residual smoothing at this CFL, which stays on for "
                           "the rest of the run (reported on stderr and "
                           "in summary.json); 0 = no fallback, the run stops (exit 3) or goes on unconverged. A step "
                           "that stops at max_pseudo_iterations while its residual falls is not redone."),
                       0.0));
  k.push_back(at_least(key("solver.multigrid_levels", T::integer, "-", "1",
                           "FAS multigrid levels in pseudo time, the finest grid included (1 = the paper's "
                           "single-grid iteration). Each coarser level halves every direction; fewer levels are "
                           "used where a direction cannot be halved (non-periodic node counts must be odd, periodic "
                           "ones even)."),
                       1));
  k.push_back(one_of(key("solver.multigrid_cycle", T::string, "-", "\"v\"",
                         "Multigrid cycle: `v` (one coarse visit per level) or `w` (two)."),
                     {"v", "w"}));
  k.push_back(key("solver.multigrid_freeze_gaps", T::boolean, "-", "false",
                  "Coarse levels freeze (as IB nodes) every fluid node whose two neighbours along a grid line "
                  "are fixed, a body's node on at least one side: a gap one coarse cell wide, as under a "
                  "sphere settling onto a wall, where the coarse correction barely couples to the flow and "
                  "stalled the fluid solves (docs/performance.md)."));
  k.push_back(at_least(key("solver.multigrid_coarsest_iterations", T::integer, "-", "0",
                           "Pseudo iterations on the coarsest multigrid level per visit; 0 = chosen per "
                           "step. In a dual-time step whose dt is much shorter than the coarsest cells' "
                           "acoustic time the pressure relaxes there like a diffusion with a small step, "
                           "and one iteration leaves its smooth modes to the cycles, which then grow with "
                           "the grid. 0 takes N^2 / (pi^2 cfl rho) iterations (at most 50; N the coarsest "
                           "level's cells across, rho = sqrt(beta) / (a0 H), a0 the BDF coefficient, H the "
                           "coarsest spacing) where rho < 1/(2 pi), one elsewhere (docs/theory.md §7a, "
                           "docs/performance.md \"Pseudo iterations per physical step\")."),
                       0));
  k.push_back(positive(key("solver.multigrid_coarsest_cfl", T::number, "-", "2.0",
                           "Pseudo-time CFL of those iterations when there is more than one (at most "
                           "`solver.cfl`): the coarse levels' second-difference dissipation is at the four "
                           "stages' stability limit at 2.8, which one iteration a visit does not feel and "
                           "repeated ones do.")));
  k.push_back(at_least(key("solver.max_pseudo_iterations", T::integer, "-", "200",
                           "Cap on pseudo iterations per physical step."),
                       1));
  k.push_back(positive(key("solver.rel_tol", T::number, "-", "1e-3",
                           "Momentum residual relative to the first pseudo iteration of the step.")));
  k.push_back(positive(key("solver.abs_tol", T::number, "-", "1e-6", "Absolute momentum residual, reference units.")));
  k.push_back(positive(key("solver.div_tol", T::number, "-", "1e-4", "Largest |div v|, reference units.")));
  k.push_back(positive(key("solver.update_tol", T::number, "-", "1e-6",
                           "Largest velocity change of the last pseudo iteration, reference units (unsteady "
                           "steps; the pressure's change is bounded through `div_tol`).")));
  k.push_back(one_of(key("solver.time_scheme", T::string, "-", "\"bdf2\"",
                         "Physical-time discretisation: `bdf2` (BDF1 on the first step) or `bdf1`."),
                     {"bdf2", "bdf1"}));

  // [time]
  k.push_back(key("time.steady", T::boolean, "-", "false", "Solve for the steady state by pseudo time alone."));
  k.push_back(positive(key("time.dt", T::number, "s", "1.0", "Physical time step (unsteady runs).")));
  k.push_back(positive(key("time.end", T::number, "s", std::nullopt, "End time; for steady runs the pseudo-time budget "
                                                                     "is `solver.max_pseudo_iterations`.")));
  k.push_back(at_least(key("time.max_steps", T::integer, "-", "0", "Stop after this many steps; 0 = no limit."), 0));

  // [boundary.<face>]
  k.push_back(one_of(key("boundary.<face>.kind", T::string, "-", "\"wall\"",
                         "Condition on the face: `wall` (no-slip), `moving_wall` (prescribed wall velocity), "
                         "`inflow` (prescribed velocity), `outflow` (zero gradient, p = `pressure`), `convective` "
                         "(non-reflecting: convective velocity, characteristic pressure), `slip` (symmetry), "
                         "`periodic` (both opposite faces)."),
                     kBoundaryKinds));
  k.push_back(sized(key("boundary.<face>.velocity", T::number_array, "m/s", "[0.0, 0.0, 0.0]",
                        "Wall velocity (`moving_wall`) or inflow velocity (`inflow`; peak value for `parabolic`)."),
                    3));
  k.push_back(one_of(key("boundary.<face>.profile", T::string, "-", "\"uniform\"",
                         "Inflow profile across the face: `uniform` or `parabolic` (zero on the face's edges)."),
                     {"uniform", "parabolic"}));
  k.push_back(key("boundary.<face>.pressure", T::number, "Pa", "0.0", "Reference pressure of `outflow`/`convective`."));
  k.push_back(sized(key("boundary.<face>.patch[].lo", T::number_array, "m", std::nullopt,
                        "Lower corner of the box selecting the face nodes this patch applies to."),
                    3));
  k.push_back(sized(key("boundary.<face>.patch[].hi", T::number_array, "m", std::nullopt,
                        "Upper corner of the patch box."),
                    3));
  k.push_back(one_of(key("boundary.<face>.patch[].kind", T::string, "-", std::nullopt,
                         "Condition on the patch (any face kind except `periodic`)."),
                     {"wall", "moving_wall", "inflow", "outflow", "convective", "slip"}));
  k.push_back(sized(key("boundary.<face>.patch[].velocity", T::number_array, "m/s", "[0.0, 0.0, 0.0]",
                        "Patch velocity, as for the face."),
                    3));
  k.push_back(one_of(key("boundary.<face>.patch[].profile", T::string, "-", "\"uniform\"",
                         "Patch inflow profile, `uniform` or `parabolic` across the patch."),
                     {"uniform", "parabolic"}));
  k.push_back(key("boundary.<face>.patch[].pressure", T::number, "Pa", "0.0", "Patch reference pressure."));

  // [immersed_boundary]
  k.push_back(one_of(key("immersed_boundary.profile", T::string, "-", "\"quadratic\"",
                         "Velocity profile of the IB reconstruction along the normal (NUMERICS §2.6): `linear` (the "
                         "paper's rule), `quadratic` (through two probes; the default) or `curved` (the "
                         "quadratic in the curvature-mapped distance s / (1 + H s), H the wall's mean curvature, faded "
                         "beyond the Oseen distance; docs/immersed-boundary.md, \"The curved profile\")."),
                     {"linear", "quadratic", "curved"}));
  k.push_back(key("immersed_boundary.viscous_pressure", T::boolean, "-", "false",
                  "Keep the viscous term of the normal momentum balance in the IB pressure's Neumann condition, "
                  "dp/dn = -a.n + mu d2u_n/dn2 (NUMERICS §2.7 neglects it; it needs the `quadratic` or `curved` "
                  "profile)."));
  k.push_back(key("immersed_boundary.all_fluid_probe", T::boolean, "-", "false",
                  "true: move the probe out until its host cell has 8 fluid nodes (the iteration-free rule); false: "
                  "the first host cell of fluid and IB nodes (probe nearer the wall)."));
  k.push_back(at_least(key("immersed_boundary.search_radius", T::number, "-", "2.0",
                           "Near-node search distance ds0 of the paper's Eq. (24), in grid spacings near the body."),
                       1.0));
  k.push_back(positive(key("immersed_boundary.traction_probe", T::number, "-", "1.5",
                           "Distance of the surface-traction probes from the surface, in grid spacings (NUMERICS "
                           "§2.11).")));
  k.push_back(one_of(key("immersed_boundary.volume_flux_correction", T::string, "-", "\"auto\"",
                         "Net volume flux correction through the IB faces (NUMERICS §2.10): `on`, `off`, or `auto` "
                         "(on when a body moves)."),
                     {"auto", "on", "off"}));

  // [[body]]
  k.push_back(key("body[].name", T::string, "-", std::nullopt, "Body name; prefixes its CSV columns (`sphere.vz`)."));
  k.push_back(one_of(key("body[].shape", T::string, "-", std::nullopt,
                         "Surface: generated `sphere`, `ellipsoid`, `box`, `cylinder`, or `mesh` read from "
                         "`body[].file` (STL ascii/binary, Wavefront OBJ)."),
                     {"sphere", "ellipsoid", "box", "cylinder", "mesh"}));
  k.push_back(key("body[].file", T::string, "-", "\"\"", "Surface mesh file for `mesh`, relative to the case file."));
  k.push_back(at_least(key("body[].triangles", T::integer, "-", "1000",
                           "Target triangle count of generated surfaces (the paper uses 350, 1000, 1900, 3800)."),
                       20));
  k.push_back(positive(key("body[].radius", T::number, "m", "0.5", "Radius of `sphere` and `cylinder`.")));
  k.push_back(sized(positive(key("body[].radii", T::number_array, "m", "[0.5, 0.5, 0.5]", "Semi-axes of `ellipsoid`.")),
                    3));
  k.push_back(sized(positive(key("body[].size", T::number_array, "m", "[1.0, 1.0, 1.0]", "Edge lengths of `box`.")), 3));
  k.push_back(positive(key("body[].length", T::number, "m", "1.0", "Length of `cylinder` along its local z axis.")));
  k.push_back(sized(key("body[].center", T::number_array, "m", std::nullopt,
                        "Position of the body's reference point (generated shapes: their centre; meshes: the file's "
                        "origin after scaling and rotation)."),
                    3));
  k.push_back(sized(key("body[].rotation", T::number_array, "deg", "[0.0, 0.0, 0.0]",
                        "Rotation about x, then y, then z, applied before translation."),
                    3));
  k.push_back(positive(key("body[].scale", T::number, "-", "1.0", "Uniform scale applied to the surface first.")));
  k.push_back(one_of(key("body[].model", T::string, "-", "\"fixed\"",
                         "Body dynamics: `fixed`, `prescribed` (motion from velocity keys), `rigid` (6-DOF "
                         "Newton-Euler), `mpm_solid` (volumetric MPM), `membrane` (MPM shell)."),
                     {"fixed", "prescribed", "rigid", "mpm_solid", "membrane"}));
  k.push_back(at_least(key("body[].density", T::number, "kg/m^3", "0.0",
                           "Solid density rho_s (`rigid`, `mpm_solid`, `membrane`)."),
                       0.0));
  k.push_back(sized(key("body[].velocity", T::number_array, "m/s", "[0.0, 0.0, 0.0]",
                        "Initial (rigid, MPM) or constant prescribed translational velocity."),
                    3));
  k.push_back(sized(key("body[].angular_velocity", T::number_array, "rad/s", "[0.0, 0.0, 0.0]",
                        "Initial or constant prescribed angular velocity about `center`."),
                    3));
  k.push_back(sized(key("body[].velocity_function", T::string_array, "m/s", "[\"\", \"\", \"\"]",
                        "Prescribed velocity components as expressions of t (s), e.g. `\"0.1*sin(2*pi*t)\"`; an "
                        "empty string keeps the constant value."),
                    3));
  k.push_back(sized(key("body[].angular_velocity_function", T::string_array, "rad/s", "[\"\", \"\", \"\"]",
                        "Prescribed angular velocity components as expressions of t."),
                    3));
  k.push_back(key("body[].two_sided", T::boolean, "-", "false",
                  "Fluid on both sides of the surface (membranes, capsules): each side reconstructed from its own "
                  "side, the fluid inside a closed region of its own. `fixed`, `prescribed` and `membrane` bodies "
                  "(a membrane in a flow must be two-sided); all bodies of a run or none."));
  k.push_back(key("body[].start_with_flow", T::boolean, "-", "false",
                  "A `membrane` or `mpm_solid` whose points start with the velocity of the initial flow at their "
                  "positions (`fluid.initial = \"wall_shear\"`), as a body without inertia would, instead of "
                  "`velocity`: an artificial membrane mass then does not have to catch up with the flow first."));
  k.push_back(one_of(key("body[].deformation_normal", T::string, "-", "\"z\"",
                         "Normal of the plane of the deformation monitors of a `membrane` (`D`, `angle_deg`): the "
                         "shear plane of a capsule in u = gamma y e_x is `z`."),
                     {"x", "y", "z"}));
  k.push_back(sized(key("body[].fixed_points", T::integer_array, "-", "[]",
                        "Indices of surface nodes held fixed (MPM bodies)."),
                    0));

  // [body.material]
  k.push_back(one_of(key("body[].material.law", T::string, "-", "\"mooney_rivlin\"",
                         "Constitutive law: `mooney_rivlin` (compressible, paper Eq. 8) or `neo_hookean` (Eq. 9)."),
                     {"mooney_rivlin", "neo_hookean"}));
  k.push_back(at_least(key("body[].material.c1", T::number, "Pa", "0.0",
                           "Mooney-Rivlin C1 in the standard convention W = C1 (I1 - 3) + C2 (I2 - 3); the paper's "
                           "c1 is C1 / 2."),
                       0.0));
  k.push_back(at_least(key("body[].material.c2", T::number, "Pa", "0.0", "Mooney-Rivlin C2 (standard convention)."),
                       0.0));
  k.push_back(at_least(key("body[].material.bulk_modulus", T::number, "Pa", "0.0",
                           "Bulk modulus k of the volumetric term k/2 (J - 1)^2; 0 = 1000 times the shear modulus."),
                       0.0));
  k.push_back(at_least(key("body[].material.thickness", T::number, "m", "0.0", "Membrane or shell thickness h0."),
                       0.0));
  k.push_back(at_least(key("body[].material.surface_modulus", T::number, "N/m", "0.0",
                           "Membrane modulus E h of the neo-Hookean capsule law W = (E h / 6)(l1^2 + l2^2 + l3^2 - "
                           "3)."),
                       0.0));
  k.push_back(one_of(key("body[].material.membrane_model", T::string, "-", "\"triangle\"",
                         "Membrane discretisation: `triangle` (constant-strain triangles) or `edge` (the paper's "
                         "edge tensions with cotangent widths)."),
                     {"triangle", "edge"}));

  // [body.mpm]
  k.push_back(at_least(key("body[].mpm.cell_size", T::number, "m", "0.0",
                           "Background-grid cell size; 0 = the mean surface edge length."),
                       0.0));
  k.push_back(at_least(key("body[].mpm.point_spacing", T::number, "m", "0.0",
                           "Lattice spacing of interior material points; 0 = half the cell size."),
                       0.0));
  k.push_back(between(key("body[].mpm.flip_ratio", T::number, "-", "0.99",
                          "FLIP fraction of the grid-to-point velocity update (1 = pure FLIP, 0 = PIC)."),
                      0.0, 1.0));
  k.push_back(between(key("body[].mpm.cfl", T::number, "-", "0.2",
                          "Solid time step as a fraction of the elastic-wave crossing time of a cell."),
                      0.0, 1.0));
  k.push_back(key("body[].mpm.subcycling", T::boolean, "-", "true",
                  "Sub-cycle the solid inside a fluid step; off, a fluid step beyond the solid limit is an error."));
  k.push_back(between(key("body[].mpm.damping", T::number, "-", "0.0",
                          "Local damping coefficient (quasi-static loading by dynamic relaxation)."),
                      0.0, 1.0));

  // [body.load]
  k.push_back(key("body[].load.pressure", T::number, "Pa", "0.0",
                  "Internal pressure on the surface (inflation), reached at `ramp_time`."));
  k.push_back(at_least(key("body[].load.ramp_time", T::number, "s", "0.0",
                           "Ramp of the internal pressure from 0, or of the stretch of `volume_stretch` from 1, "
                           "linear after `ramp_onset`; 0 = applied at once."),
                       0.0));
  k.push_back(at_least(key("body[].load.ramp_onset", T::number, "s", "0.0",
                           "The ramp's rate rises smoothly from 0 over this time (3u^2 - 2u^3, u = t / onset), at "
                           "most `ramp_time`; 0 = linear from the start, which starts the body impulsively."),
                       0.0));
  k.push_back(positive(key("body[].load.volume_stretch", T::number, "-", "1.0",
                           "A membrane in a flow: its enclosed volume grows to `volume_stretch`^3 times the initial "
                           "one over `ramp_time`, the fluid inside pumped in uniformly; the interior pressure follows "
                           "(series `pressure_jump`).")));

  // [coupling]
  k.push_back(one_of(key("coupling.scheme", T::string, "-", "\"strong\"",
                         "`explicit` (the paper's staggered sequence) or `strong` (sub-iterations with Aitken "
                         "relaxation)."),
                     {"explicit", "strong"}));
  k.push_back(positive(key("coupling.tolerance", T::number, "-", "1e-4",
                           "Strong scheme: sub-iterations stop when the interface force and torque / size of the "
                           "bodies change by less than this fraction of their size (or of the net weight).")));
  k.push_back(at_least(key("coupling.max_iterations", T::integer, "-", "20",
                           "Cap on coupling sub-iterations (fluid solves) per step; a step that reaches it is "
                           "counted unconverged."),
                       1));
  k.push_back(between(key("coupling.relaxation", T::number, "-", "0.5",
                          "First relaxation factor of every step (Aitken), or the constant one (`aitken` = false)."),
                      0.0, 1.0));
  k.push_back(key("coupling.aitken", T::boolean, "-", "true", "Aitken update of the relaxation factor."));
  k.push_back(key("coupling.reuse_relaxation", T::boolean, "-", "false",
                  "Strong scheme with Aitken: start every step from the first Aitken factor of the last step "
                  "that computed one instead of `relaxation` (the added mass that sets it changes little from "
                  "step to step; docs/fsi.md)."));
  k.push_back(key("coupling.fluid_limited", T::boolean, "-", "false",
                  "Strong scheme: end a step's sub-iterations once a fluid solve after the first needs no pseudo "
                  "iteration (the fluid already meets its per-step tests for the new interface), even above "
                  "`tolerance`: the coupling cannot get closer than the fluid solve's own accuracy (counted in "
                  "summary.json `fluid_limited_steps`; docs/fsi.md)."));
  k.push_back(at_least(key("coupling.first_solve_tolerance_factor", T::number, "-", "1.0",
                           "Strong scheme: a step's first fluid solve ends once the per-step tests "
                           "(`solver.rel_tol`, `div_tol`, `update_tol`) hold this many times looser. Its load only "
                           "sets the first relaxed update; the later solves continue from its iterate to the full "
                           "tests, and a step never ends on the loosened one (docs/fsi.md)."),
                       1.0));
  k.push_back(key("coupling.quasi_newton", T::boolean, "-", "false",
                  "Strong scheme: IQN-ILS (an inverse Jacobian fitted to the step's iterates) instead of Aitken "
                  "after the first relaxed sub-iteration; for membranes, whose many shape modes no single factor "
                  "covers (docs/fsi.md)."));
  k.push_back(key("coupling.predictor", T::boolean, "-", "true",
                  "Strong scheme: start a step from the force extrapolated from the last two steps."));
  k.push_back(at_least(key("coupling.wall_gap", T::number, "-", "3.0",
                           "A free body that comes within this many grid spacings of the domain boundary, or "
                           "would in its next step at its present velocity, ends the run (no contact model; the "
                           "IB nodes facing the wall need about three spacings of fluid for their probes)."),
                       0.0));
  k.push_back(one_of(key("coupling.membrane_load", T::string, "-", "\"balance\"",
                         "Vertex loads of a `membrane`: `balance`, the momentum the discrete fluid equations put "
                         "into its IB nodes (the balance force, per vertex), or `probes`, the surface tractions of "
                         "both sides (low on coarse grids; docs/fsi.md)."),
                     {"balance", "probes"}));

  // [output]
  k.push_back(key("output.dir", T::string, "-", "\"\"", "Output folder; empty = `out/<case.name>/`."));
  k.push_back(at_least(key("output.field_every", T::integer, "-", "10",
                           "Write fields (.vts/.pvts, surfaces .vtp, points .vtu) every this many steps; 0 = only "
                           "the final state."),
                       0));
  k.push_back(at_least(key("output.csv_every", T::integer, "-", "1", "Append a row to series.csv every this many "
                                                                        "steps."),
                       1));
  k.push_back(at_least(key("output.checkpoint_every", T::integer, "-", "100",
                           "Write a checkpoint every this many steps (the last good one is kept); 0 = only at the "
                           "end and on interruption."),
                       0));
  k.push_back(
      key("output.pseudo_history", T::boolean, "-", "false",
          "Also write `pseudo_history.csv`: one row per convergence test of every fluid solve (every "
          "pseudo iteration of every step and coupling sub-iteration) with its residual, divergence, "
          "update and the node of the largest momentum residual (columns under the output folder layout at the top "
          "of docs/case-reference.md)."));
  k.push_back(key("output.coupling_history", T::boolean, "-", "false",
                  "Also write `coupling_history.csv` (a case with bodies moved by the coupling): one row per "
                  "coupling sub-iteration of every step with its fluid solve's "
                  "pseudo iterations and residual, the interface change and Aitken's factor (columns under the "
                  "output folder layout at the top of docs/case-reference.md)."));
  k.push_back(key("output.metrics", T::boolean, "-", "false",
                  "Also write the grid metrics (Jacobian, face areas) into the field files."));

  // [[monitor]]
  k.push_back(key("monitor[].name", T::string, "-", std::nullopt, "Monitor name; prefixes its CSV columns."));
  k.push_back(sized(key("monitor[].position", T::number_array, "m", std::nullopt, "Probe point."), 3));
  k.push_back(one_of(key("monitor[].quantities", T::string_array, "-", "[\"u\", \"v\", \"w\", \"p\"]",
                         "Quantities sampled at the probe: velocity components `u`, `v`, `w`, pressure `p`."),
                     {"u", "v", "w", "p"}));
  return k;
}

std::vector<SectionSpec> build_sections() {
  return {
      {"case", true, false, "Identity of the run."},
      {"grid", false, false, "The structured curvilinear grid (omit together with [fluid] for a solid-only run)."},
      {"fluid", false, false, "Fluid properties and gravity (omit together with [grid] for a solid-only run)."},
      {"solver", false, false, "Flow-solver numerics (artificial compressibility, dual time stepping)."},
      {"time", true, false, "Physical time."},
      {"boundary", false, false, "Boundary conditions, one sub-table per face."},
      {"boundary.<face>", false, false, "One face of the grid: `xmin`, `xmax`, `ymin`, `ymax`, `zmin`, `zmax`."},
      {"boundary.<face>.patch[]", false, true, "Part of a face with its own condition."},
      {"immersed_boundary", false, false, "Numerics of the sharp-interface immersed boundary."},
      {"body[]", false, true, "An immersed body."},
      {"body[].material", false, false, "The body's material."},
      {"body[].mpm", false, false, "Material point method numerics."},
      {"body[].load", false, false, "Prescribed loads."},
      {"coupling", false, false, "Fluid-structure coupling."},
      {"output", false, false, "What is written and how often."},
      {"monitor[]", false, true, "A probe sampled into series.csv."},
  };
}

}  // namespace

const std::vector<KeySpec>& case_keys() {
  static const std::vector<KeySpec> keys = build_keys();
  return keys;
}

const std::vector<SectionSpec>& case_sections() {
  static const std::vector<SectionSpec> s = build_sections();
  return s;
}

const KeySpec* find_key(const std::string& p) {
  for (const auto& k : case_keys())
    if (k.path == p) return &k;
  return nullptr;
}

const SectionSpec* find_section(const std::string& p) {
  for (const auto& s : case_sections())
    if (s.path == p) return &s;
  return nullptr;
}

const std::vector<std::string>& face_names() {
  static const std::vector<std::string> f = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  return f;
}

std::string type_name(const KeySpec& k) {
  const std::string n = k.length > 0 ? fmt::format("[{}]", k.length) : "[]";
  switch (k.type) {
    case T::integer: return "integer";
    case T::number: return "number";
    case T::string: return "string";
    case T::boolean: return "boolean";
    case T::number_array: return "number" + n;
    case T::integer_array: return "integer" + n;
    case T::string_array: return "string" + n;
  }
  return "?";
}

std::string default_text(const KeySpec& k) {
  if (k.derived) return fmt::format("{} if {} else {}", k.derived->if_true, k.derived->on, k.derived->if_false);
  return k.def ? *k.def : "required";
}

std::string markdown_row(const KeySpec& k) {
  std::string range;
  if (k.min && k.max)
    range = fmt::format(" Range [{}, {}].", *k.min, *k.max);
  else if (k.min)
    range = fmt::format(" {} {}.", k.min_exclusive ? "Greater than" : "At least", *k.min);
  std::string choices;
  if (!k.choices.empty()) {
    choices = " One of";
    for (size_t i = 0; i < k.choices.size(); ++i) choices += fmt::format("{} `{}`", i ? "," : "", k.choices[i]);
    choices += ".";
  }
  return fmt::format("| `{}` | {} | {} | {} | {}{}{} |", k.path, type_name(k), k.unit,
                     k.required() ? std::string("required") : fmt::format("`{}`", default_text(k)), k.doc, range,
                     choices);
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace hibmpm
