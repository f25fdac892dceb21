#include "coupling/setup.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "grid/plot3d.hpp"
#include "ib/mesh_checks.hpp"
#include "util/errors.hpp"

namespace hibmpm {

namespace {
GridRecipe recipe_without_ranks(const GridConfig& g) {
  if (g.type == "annulus")
    return annulus_grid(g.nodes, g.r_inner, g.r_outer, g.lo[2], g.hi[2], g.periodic[2], g.stretch[0]);
  if (g.type == "plot3d") {
    std::optional<Plot3DFormat> format;  // binary layouts are detected
    if (g.format == "ascii") format = Plot3DFormat{};
    Plot3DGrid p = read_plot3d(g.file, format);
    for (auto* a : {&p.x, &p.y, &p.z})
      for (double& v : *a) v *= g.scale;
    std::array<Vec3, 3> shift{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    for (int d = 0; d < 3; ++d) shift[d][d] = g.period[d];
    GridRecipe r = plot3d_recipe(p, g.periodic, shift);
    if (r.layout.n != g.nodes)
      throw InputError(fmt::format("{}: the grid has {} x {} x {} nodes but grid.nodes = [{}, {}, {}]",
                                   g.file.string(), r.layout.n[0], r.layout.n[1], r.layout.n[2], g.nodes[0],
                                   g.nodes[1], g.nodes[2]));
    return r;
  }
  return cartesian_grid(g.nodes, g.lo, g.hi, g.periodic, g.stretch);
}
}  // namespace

GridRecipe make_grid_recipe(const GridConfig& g) {
  GridRecipe r = recipe_without_ranks(g);
  r.layout.ranks = g.ranks;
  return r;
}

Aabb domain_box(const GridRecipe& r) {
  Aabb box;
  const Int3 n = r.layout.n;
  for (int d = 0; d < 3; ++d) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    for (int side : {0, n[d] - 1})
      for (int j = 0; j < n[a]; ++j)
        for (int k = 0; k < n[b]; ++k) {
          Int3 ijk;
          ijk[d] = side, ijk[a] = j, ijk[b] = k;
          box.add(r.map(ijk[0], ijk[1], ijk[2]));
        }
  }
  return box;
}

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

SurfaceMesh generated_shape(const BodyConfig& b) {
  const int n = b.triangles;
  if (b.shape == "sphere") return sphere_surface(n, b.radius);
  if (b.shape == "ellipsoid") return ellipsoid_surface(std::max(1, int(std::lround(std::sqrt(n / 20.0)))), b.radii);
  if (b.shape == "box")
    return box_surface(-0.5 * b.size, 0.5 * b.size, std::max(1, int(std::lround(std::sqrt(n / 12.0)))));
  // Cylinder: side 2 s l and caps 2 s (2 r - 1) triangles for s segments, l layers, r rings of
  // edge e; e from the count (4 pi R (L + 2 R) / e^2 triangles).
  const double R = b.radius, L = b.length, e = std::sqrt(4.0 * std::numbers::pi * R * (L + 2.0 * R) / n);
  const int segments = std::max(8, int(std::lround(2.0 * std::numbers::pi * R / e)));
  const int layers = std::max(1, int(std::lround(L / e))), rings = std::max(1, int(std::lround(R / e)));
  return cylinder_surface(R, -0.5 * L, 0.5 * L, segments, layers, rings);
}

}  // namespace

NamedSurface body_surface(const CaseFile& f, const CaseConfig& c, std::size_t index, std::string* note) {
  const BodyConfig& b = c.bodies.at(index);
  const std::string at = fmt::format("body[{}]", index);
  NamedSurface s;
  if (b.shape == "mesh") {
    try {
      s = read_surface(b.file);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}{} ('{}'): {}", f.where(at + ".file"), at, b.name, e.what()));
    }
  } else {
    s.mesh = generated_shape(b);
    s.source.name = fmt::format("{} '{}' (generated {})", at, b.name, b.shape);
  }
  scale(s.mesh, Vec3::Constant(b.scale));
  const Vec3 a = b.rotation_deg * kDegree;
  rotate(s.mesh, rotation(Vec3::UnitZ(), a.z()) * rotation(Vec3::UnitY(), a.y()) * rotation(Vec3::UnitX(), a.x()));
  translate(s.mesh, b.center);
  std::string report;
  try {
    report = validate_surface(s);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}{} ('{}'): {}", f.where(at + (b.shape == "mesh" ? ".file" : ".shape")), at, b.name, e.what()));
  }
  if (note && !report.empty()) *note = fmt::format("{} ('{}'): {}", at, b.name, report);
  return s;
}

std::vector<NamedSurface> flow_body_surfaces(const CaseFile& f, const CaseConfig& c, const Aabb& domain,
                                             std::vector<std::string>* notes) {
  std::vector<NamedSurface> out;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    std::string note;
    out.push_back(body_surface(f, c, b, &note));
    if (notes && !note.empty()) notes->push_back(note);
    const std::string at = fmt::format("body[{}]", b);
    try {
      check_inside_domain(out.back().mesh, out.back().source, domain);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}{}", f.where(at + ".center"), e.what()));
    }
  }
  try {
    check_no_overlap(out);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}{}", f.where("body[0].name"), e.what()));
  }
  return out;
}

Scaling choose_scaling(const CaseConfig& c, const Vec3& extent, double body_length, double body_speed) {
  Scaling s;
  s.density = c.fluid.density;
  s.length = c.fluid.reference_length > 0 ? c.fluid.reference_length
             : body_length > 0            ? body_length
                                          : extent.minCoeff();
  double speed = c.fluid.reference_velocity;
  if (speed <= 0) {
    speed = body_speed;
    for (const auto& f : c.faces) {
      speed = std::max(speed, f.condition.velocity.norm());
      for (const auto& p : f.patches) speed = std::max(speed, p.condition.velocity.norm());
    }
  }
  if (speed <= 0) speed = c.fluid.viscosity / (c.fluid.density * s.length);
  s.velocity = speed;
  return s;
}

}  // namespace hibmpm
