#pragma once
// Point-triangle and segment/ray-triangle primitives of the immersed-boundary search.
#include <array>

#include "grid/index.hpp"

namespace hibmpm {

/// Part of a triangle a closest point lies on.
enum class TriFeature : unsigned char { face, edge, vertex };

struct TrianglePoint {
  Vec3 point;                     // closest point on the triangle
  std::array<double, 3> weights;  // its barycentric weights (sum 1, all >= 0)
  TriFeature feature;             // face interior, edge or vertex (weights below 1e-9 count as 0)
  int local;                      // edge: the vertex opposite the edge; vertex: which vertex; face: -1
  double distance2;               // |p - point|^2
};

/// Exact closest point of p on the triangle (a, b, c) (Ericson, Real-Time Collision Detection
/// 5.1.5: Voronoi regions of vertices, edges and face).
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Outcome of an axis-parallel ray against one triangle.
enum class RayHit : unsigned char { miss, hit, degenerate };

/// Ray from p along +axis (sign > 0) or -axis: hit when it crosses the triangle's interior
/// at a positive distance; degenerate when it passes within a relative 1e-10 of an edge or
/// vertex, or meets the triangle at the origin (distance <= on_surface), so the crossing
/// count cannot be trusted and another direction must be used.
RayHit axis_ray_triangle(const Vec3& p, int axis, int sign, const Vec3& a, const Vec3& b, const Vec3& c,
                         double on_surface);

/// Whether the closed segment [p, q] meets the closed triangle (a, b, c), coplanar overlaps
/// included.
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);
/// Whether the open segment (p, q) crosses the open triangle (a, b, c) transversally at one
/// point: every orientation involved is away from zero by more than `eps` (a volume), so
/// touching, grazing and coplanar configurations do not count.
bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double eps);

}  // namespace hibmpm
