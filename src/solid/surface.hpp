#pragma once
// Closed triangulated surfaces as plain data (vertices + triangles), with the few geometric
// queries the solid module needs. Triangles are oriented counter-clockwise seen from outside.
// Generators here are simple ones for tests; a later module supplies real surface meshes.
#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "grid/index.hpp"

namespace hibmpm {

using Tri = std::array<int, 3>;

struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> triangles;
};

/// Geodesic sphere: each icosahedron face split into frequency^2 triangles, vertices projected
/// onto the sphere. 20 f^2 triangles, 10 f^2 + 2 vertices (f = 4, 7, 14 -> 320, 980, 3920).
SurfaceMesh icosphere(int frequency, double radius, const Vec3& centre = Vec3::Zero());
/// The six faces of the box [lo, hi], each split into 2 n^2 triangles.
SurfaceMesh box_surface(const Vec3& lo, const Vec3& hi, int n = 1);

double surface_area(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Enclosed volume (divergence theorem; positive for outward orientation).
double enclosed_volume(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Generalised winding number (sum of signed solid angles / 4 pi): 1 inside, 0 outside.
double winding_number(const std::vector<Vec3>& x, const std::vector<Tri>& tris, const Vec3& p);
/// Lumped (one third) area of every vertex: sum over its triangles of area / 3.
std::vector<double> vertex_areas(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Adds the follower pressure load p * (area vector)/3 of every triangle to its vertices
/// (= p dV/dx_s exactly for a closed polyhedron; NUMERICS §3.6 "p n_s A_s").
void add_pressure_forces(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double p, std::vector<Vec3>& f);

}  // namespace hibmpm
