#pragma once
// Metric terms of the curvilinear grid (paper Eq. 1: xi^l_{x_m}, J, g^{rl}) in
// the finite-volume form that preserves a uniform flow exactly on any grid.
//
// Every node owns the dual cell whose corners are the centroids of its eight
// surrounding cells. The face between nodes p and p+e_l carries the area
// vector S^l = (grad xi^l / J)_{p+1/2 e_l}, the cross product of the face
// diagonals, so the six face vectors of each dual cell sum to zero to
// round-off (geometric conservation law). The face of direction l at
// p + 1/2 e_l is stored at index p.
#include <array>
#include <type_traits>

#include "grid/grid.hpp"

namespace hibmpm {

struct Metrics {
  explicit Metrics(const Grid& grid);

  /// Face area vectors S^l_m at faces p + 1/2 e_l: face_area[l][m].
  std::array<std::array<Field, 3>, 3> face_area;
  /// (g^{rl} / J) at faces p + 1/2 e_l: face_g[l][r] = J_f S^l_f . S^r_f.
  std::array<std::array<Field, 3>, 3> face_g;
  /// xi^l_{x_m} / J at nodes: node_area[l][m] = (S^l_{p+1/2} + S^l_{p-1/2}) / 2.
  std::array<std::array<Field, 3>, 3> node_area;
  /// Dual-cell volume 1/J at nodes.
  Field volume;
  /// True on every rank when every face is normal to its grid direction (S^l
  /// parallel to e_l, g^{rl} = 0 for r != l, to 1e-12 relative): stretched
  /// Cartesian grids, the paper's cases. The flux kernels then skip the
  /// transverse area components and the cross derivatives of the viscous flux.
  bool rectilinear = false;
  /// True on every rank when the grid is also uniform where the flux kernels look: every face
  /// of a node off the boundary of a non-periodic direction has the same S^l_l and g^{ll}/J per
  /// direction, and every such node the same volume, to 1e-12 relative (a uniform Cartesian
  /// grid: the ten Cate box at the paper's resolution). The kernels then read these constants
  /// instead of six metric fields and the volume, a third of the memory traffic of a residual.
  bool uniform = false;
  std::array<double, 3> uniform_area{};  // S^l_l
  std::array<double, 3> uniform_g{};     // g^{ll}/J
  double uniform_volume = 0.0;

  /// Largest |sum of the six outward face vectors| / (sum of their magnitudes)
  /// over owned nodes (all ranks): the discrete GCL defect, round-off sized.
  double gcl_defect() const;
};

/// The specialisation of the metric terms a flux kernel is compiled for (Metrics::rectilinear,
/// Metrics::uniform).
enum class MetricKind { general, rectilinear, uniform };
inline MetricKind metric_kind(const Metrics& m) {
  return m.uniform ? MetricKind::uniform : m.rectilinear ? MetricKind::rectilinear : MetricKind::general;
}
inline const char* metric_kind_name(MetricKind k) {
  return k == MetricKind::uniform ? "uniform" : k == MetricKind::rectilinear ? "rectilinear" : "general";
}
/// f(std::integral_constant<MetricKind, K>{}) for the kind K of m: the one dispatch of every
/// kernel compiled per kind.
template <class F>
void with_metric_kind(const Metrics& m, F&& f) {
  switch (metric_kind(m)) {
    case MetricKind::uniform: return f(std::integral_constant<MetricKind, MetricKind::uniform>{});
    case MetricKind::rectilinear: return f(std::integral_constant<MetricKind, MetricKind::rectilinear>{});
    case MetricKind::general: return f(std::integral_constant<MetricKind, MetricKind::general>{});
  }
}

}  // namespace hibmpm
