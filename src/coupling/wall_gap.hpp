#pragma once
// The wall-gap stop of free solids (there is no contact model): a body ends the run once it
// comes within a margin of the domain boundary, or would within its next step at its present
// velocity. The test follows a step, so a step long enough to carry the body across the margin
// would otherwise be solved with the probes of the IB nodes facing the wall outside the fluid.
#include <vector>

#include "ib/surface.hpp"

namespace hibmpm {

/// Box of the vertices now and after moving for dt at their velocities (vertex by vertex).
Aabb swept_box(const std::vector<Vec3>& vertices, const std::vector<Vec3>& velocities, double dt);

/// True when `box` comes within `gap` of any face of `domain` (or beyond it).
bool within_gap(const Aabb& box, const Aabb& domain, double gap);

}  // namespace hibmpm
