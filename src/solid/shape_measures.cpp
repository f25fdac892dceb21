#include "solid/shape_measures.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solid/rigid_body.hpp"

namespace hibmpm {

ShapeMeasures shape_measures(const SurfaceMesh& surface, int normal_axis) {
  if (normal_axis < 0 || normal_axis > 2) throw std::invalid_argument("shape_measures: normal_axis is 0, 1 or 2");
  const MassProperties p = solid_mass_properties(surface, 1.0);
  ShapeMeasures s;
  s.volume = p.mass;
  s.centre = p.centre;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  const double trace = p.inertia.trace();
  Vec3 axis;
  for (int k = 0; k < 3; ++k) axis[k] = std::sqrt(std::max(0.0, 2.5 * (trace - 2.0 * eig.eigenvalues()[k]) / p.mass));
  s.semi_axes = axis;
  std::sort(s.semi_axes.data(), s.semi_axes.data() + 3, std::greater<>());
  int out = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(eig.eigenvectors()(normal_axis, k)) > std::abs(eig.eigenvectors()(normal_axis, out))) out = k;
  const int a = (out + 1) % 3, b = (out + 2) % 3;
  const int major = axis[a] >= axis[b] ? a : b, minor = major == a ? b : a;
  s.taylor = (axis[major] - axis[minor]) / (axis[major] + axis[minor]);
  const int u = (normal_axis + 1) % 3, v = (normal_axis + 2) % 3;
  const Vec3 e = eig.eigenvectors().col(major);
  double angle = std::atan2(e[v], e[u]);  // the axis has no sign: fold into (-pi/2, pi/2]
  if (angle > M_PI / 2) angle -= M_PI;
  if (angle <= -M_PI / 2) angle += M_PI;
  s.inclination = angle;
  return s;
}

}  // namespace hibmpm
