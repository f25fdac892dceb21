#pragma once
// Deformation measures of a closed surface (capsules, soft particles; paper §5.3-5.4): the
// ellipsoid with the same volume inertia tensor, its semi-axes and, in a chosen plane (the shear
// plane of a capsule), the Taylor parameter D = (L - B) / (L + B) and the inclination of L.
#include "solid/surface.hpp"

namespace hibmpm {

struct ShapeMeasures {
  double volume = 0.0;
  Vec3 centre = Vec3::Zero();
  Vec3 semi_axes = Vec3::Zero();  // of the equivalent ellipsoid, largest first
  double taylor = 0.0;            // D = (L - B) / (L + B) of the two principal axes in the plane
  double inclination = 0.0;       // angle (rad) of L from the plane's first axis towards its second
  /// The aspect ratio of the equivalent ellipsoid, largest over smallest semi-axis.
  double aspect_ratio() const { return semi_axes[2] > 0.0 ? semi_axes[0] / semi_axes[2] : 0.0; }
};

/// Ellipsoid semi-axes s_k^2 = 5 (tr I - 2 I_k) / (2 V) from the principal moments I_k of the
/// enclosed volume. `normal_axis` (0, 1, 2 = x, y, z) is the normal of the plane of D: the
/// principal axis nearest to it is left out, and the plane's axes follow cyclically (z: x then y).
ShapeMeasures shape_measures(const SurfaceMesh& surface, int normal_axis = 2);

}  // namespace hibmpm
