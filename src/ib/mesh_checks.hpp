#pragma once
// Checks of body surfaces before they enter the immersed-boundary search. Problems throw
// InputError (exit 2) naming the surface's file and the offending triangle/edge/line; an
// inconsistent orientation is repaired and reported.
#include <string>
#include <vector>

#include "ib/surface.hpp"
#include "ib/surface_io.hpp"

namespace hibmpm {

/// Vertex indices in range; no degenerate triangle (repeated vertex, or zero area: twice the
/// area below 1e-12 of the longest edge squared).
void check_triangles(const SurfaceMesh& m, const SurfaceSource& src);
/// Every edge shared by exactly two triangles: no boundary edge (the surface is closed) and
/// no non-manifold edge (three or more triangles).
void check_closed_manifold(const SurfaceMesh& m, const SurfaceSource& src);
/// No two triangles without a common vertex cross each other (an edge of one passing through
/// the other's interior): a surface folded through itself, or two closed parts crossing, has
/// no inside. Touching and coplanar contacts, and folds between triangles that share a vertex,
/// are not detected.
void check_no_self_intersection(const SurfaceMesh& m, const SurfaceSource& src);
/// Makes the orientation consistent across every edge and the normals outward (positive
/// enclosed volume per connected component). Returns a report of what was flipped, empty if
/// nothing was. Requires a closed manifold mesh; throws if it is not orientable.
std::string orient_outward(SurfaceMesh& m, const SurfaceSource& src);
/// All of the above, in that order; returns the orientation report.
std::string validate_surface(NamedSurface& s);

/// The body lies strictly inside the domain's bounding box.
void check_inside_domain(const SurfaceMesh& m, const SurfaceSource& src, const Aabb& domain);
/// No two bodies intersect (a triangle of one crossing a triangle of the other, touching
/// included) or contain one another.
void check_no_overlap(const std::vector<NamedSurface>& bodies);

}  // namespace hibmpm
