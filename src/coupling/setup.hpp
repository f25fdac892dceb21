#pragma once
// From the typed case to the objects a run is made of: the grid recipe and
// the non-dimensionalisation (SI in the case and the output, reference units
// inside the solvers).
#include "grid/generators.hpp"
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

/// Reference scales from the case (given, or chosen from the bodies, the
/// boundary speeds and the domain; see fluid.reference_length/velocity).
Scaling choose_scaling(const CaseConfig& c, const Vec3& domain_extent);

}  // namespace hibmpm
