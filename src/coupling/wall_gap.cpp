#include "coupling/wall_gap.hpp"

#include <cstddef>

namespace hibmpm {

Aabb swept_box(const std::vector<Vec3>& vertices, const std::vector<Vec3>& velocities, double dt) {
  Aabb box;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    box.add(vertices[v]);
    box.add(vertices[v] + dt * velocities[v]);
  }
  return box;
}

bool within_gap(const Aabb& box, const Aabb& domain, double gap) {
  return (box.lo.array() - gap <= domain.lo.array()).any() || (box.hi.array() + gap >= domain.hi.array()).any();
}

}  // namespace hibmpm
