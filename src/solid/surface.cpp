#include "solid/surface.hpp"

namespace hibmpm {

std::vector<double> vertex_areas(const std::vector<Vec3>& x, const std::vector<Tri>& tris) {
  std::vector<double> a(x.size(), 0.0);
  for (const Tri& t : tris) {
    const double at = triangle_area(x, t);
    for (int v : t) a[v] += at / 3.0;
  }
  return a;
}

void add_pressure_forces(const std::vector<Vec3>& x, const std::vector<Tri>& tris, double p, std::vector<Vec3>& f) {
  for (const Tri& t : tris) {
    const Vec3 load = (p / 6.0) * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);  // p * area vector / 3
    for (int v : t) f[v] += load;
  }
}

}  // namespace hibmpm
