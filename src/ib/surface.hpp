#pragma once
// Closed triangulated surfaces as plain data (vertices + triangles): the body surfaces of the
// immersed boundary and the membranes/shells of the solid. Triangles are oriented
// counter-clockwise seen from outside (outward normals). Built-in generators, rigid
// transforms and the global geometric queries (area, enclosed volume, winding number).
#include <array>
#include <string>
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
/// The icosphere whose triangle count 20 f^2 is nearest to `triangles` (350 -> 320,
/// 1000 -> 980, 1900 -> 2000, 3800 -> 3920, 16000 -> 15680).
SurfaceMesh sphere_surface(int triangles, double radius, const Vec3& centre = Vec3::Zero());
/// Icosphere of frequency f mapped onto the ellipsoid with semi-axes `axes` (x, y, z).
SurfaceMesh ellipsoid_surface(int frequency, const Vec3& axes, const Vec3& centre = Vec3::Zero());
/// The six faces of the box [lo, hi], each split into 2 n^2 triangles.
SurfaceMesh box_surface(const Vec3& lo, const Vec3& hi, int n = 1);
/// Closed circular cylinder along z: radius r, z in [z_lo, z_hi], `segments` around,
/// `layers` along the axis, caps triangulated in `rings` concentric rings.
SurfaceMesh cylinder_surface(double radius, double z_lo, double z_hi, int segments, int layers, int rings = 1,
                             const Vec3& centre = Vec3::Zero());
/// Closed thick-walled tube along z (the solid between r_inner and r_outer, z in [z_lo, z_hi]):
/// outer wall facing away from the axis, inner wall towards it, annular caps; `segments`
/// around, `layers` along the axis. A fixed outer cylinder whose fluid lies inside it.
SurfaceMesh tube_surface(double r_inner, double r_outer, double z_lo, double z_hi, int segments, int layers,
                         const Vec3& centre = Vec3::Zero());
/// Torus around the z axis: tube centre radius R, tube radius r, n_major x n_minor quads
/// (two triangles each). Vertices lie on the analytic torus.
SurfaceMesh torus_surface(double R, double r, int n_major, int n_minor, const Vec3& centre = Vec3::Zero());

/// x -> s * x (componentwise), about the origin.
void scale(SurfaceMesh& m, const Vec3& s);
/// x -> R x about the origin (R a rotation matrix; an improper R also flips the triangles).
void rotate(SurfaceMesh& m, const Eigen::Matrix3d& R);
void translate(SurfaceMesh& m, const Vec3& d);
/// Rotation by `angle` (radians) about `axis`.
Eigen::Matrix3d rotation(const Vec3& axis, double angle);

Vec3 triangle_normal(const std::vector<Vec3>& x, const Tri& t);  // unit, zero if degenerate
double triangle_area(const std::vector<Vec3>& x, const Tri& t);
double surface_area(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Enclosed volume (divergence theorem; positive for outward orientation).
double enclosed_volume(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// First moment of the enclosed volume, the integral of x dV (its centroid times its volume).
Vec3 volume_moment(const std::vector<Vec3>& x, const std::vector<Tri>& tris);
/// Mean distance of the vertices from their mean (a sphere's radius; a membrane's mean stretch
/// against its value at rest).
double mean_vertex_radius(const std::vector<Vec3>& x);
/// Mean curvature H = (k1 + k2) / 2 of every triangle (positive where the surface bulges along its
/// normal: 1/R on a sphere of radius R): half the surface divergence of the vertex normals
/// interpolated linearly over the triangle. A corner's normal averages (area-weighted) the normals
/// of the faces at that vertex within `feature_angle` (radians) of the triangle's own, so a sharp
/// edge (a box) is not smeared into curvature.
std::vector<double> triangle_mean_curvature(const SurfaceMesh& m, double feature_angle = 0.5);
/// Generalised winding number (sum of signed solid angles / 4 pi): 1 inside, 0 outside.
double winding_number(const std::vector<Vec3>& x, const std::vector<Tri>& tris, const Vec3& p);

/// Axis-aligned bounding box of the vertices.
struct Aabb {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return lo.x() > hi.x(); }
  bool overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
  Aabb grown(double by) const { return {lo - Vec3::Constant(by), hi + Vec3::Constant(by)}; }
};
Aabb bounding_box(const std::vector<Vec3>& x);

}  // namespace hibmpm
