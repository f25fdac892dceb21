#pragma once
// From the typed case to the objects a run is made of: the grid recipe and
// the non-dimensionalisation (SI in the case and the output, reference units
// inside the solvers).
#include <vector>

#include "grid/generators.hpp"
#include "ib/surface_io.hpp"
#include "io/case_config.hpp"

namespace hibmpm {

/// Layout and coordinates of the case's grid (reads the Plot3D file if any).
GridRecipe make_grid_recipe(const GridConfig& g);

/// Reference scales: length L, velocity U, density rho_f; time L/U, pressure rho U^2.
struct Scaling {
  double length = 1.0, velocity = 1.0, density = 1.0;
  double time() const { return length / velocity; }
  double pressure() const { return density * velocity * velocity; }
  double reynolds(double viscosity) const { return density * velocity * length / viscosity; }
};

/// Bounding box of the grid's boundary nodes (the domain, for a grid whose boundary is its hull).
Aabb domain_box(const GridRecipe& r);

/// Body b's surface at t = 0 in SI units: generated (about the origin) or read, scaled, rotated
/// about x, then y, then z, moved by `center`, then checked (closed, manifold, no degenerate
/// triangle; an inconsistent or inward orientation is fixed and reported in `note`). Generated
/// shapes get about `triangles` triangles. Throws InputError naming the body's key or file.
NamedSurface body_surface(const CaseFile& f, const CaseConfig& c, std::size_t b, std::string* note = nullptr);

/// Every body of a flow case, each inside `domain` and none overlapping another (InputError
/// naming the bodies otherwise); `notes` gets one line per repaired orientation.
std::vector<NamedSurface> flow_body_surfaces(const CaseFile& f, const CaseConfig& c, const Aabb& domain,
                                             std::vector<std::string>* notes = nullptr);

/// Reference scales from the case (given, or chosen from the bodies, the
/// boundary speeds and the domain; see fluid.reference_length/velocity).
/// `body_length`: the first body's diameter, 0 without bodies; `body_speed`: the
/// largest speed of a body point, 0 without moving bodies.
Scaling choose_scaling(const CaseConfig& c, const Vec3& domain_extent, double body_length = 0.0,
                       double body_speed = 0.0);

}  // namespace hibmpm
