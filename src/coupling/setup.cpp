#include "coupling/setup.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "grid/plot3d.hpp"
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

Scaling choose_scaling(const CaseConfig& c, const Vec3& extent) {
  Scaling s;
  s.density = c.fluid.density;
  s.length = c.fluid.reference_length > 0 ? c.fluid.reference_length : extent.minCoeff();
  double speed = c.fluid.reference_velocity;
  if (speed <= 0) {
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
