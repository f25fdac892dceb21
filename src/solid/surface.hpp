#pragma once
// The solid module's use of the closed triangulated surfaces of ib/surface.hpp (SurfaceMesh,
// generators, area/volume/winding number): the vertex loads of membranes and shells.
#include <vector>

#include "ib/surface.hpp"

namespace hibmpm {

/// Lumped (one third) area of every vertex: sum over its triangles of area / 3.
std::vector<double> vertex_areas(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Adds the follower pressure load p * (area vector)/3 of every triangle to its vertices
/// (= p dV/dx_s exactly for a closed polyhedron; NUMERICS §3.6 "p n_s A_s").
void add_pressure_forces(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double p, std::vector<Vec3>& f);

}  // namespace hibmpm
