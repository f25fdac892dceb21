#pragma once
// Cartesian background grid of 8-node cells for the MPM (paper §3.2, NUMERICS §3.2).
// Independent of the fluid grid; all nodal data are discarded every step, and the grid is
// re-fitted to the body every step: the box enclosing the points plus `pad` cells, with nodes on
// the fixed lattice anchor + h (i, j, k) so that re-fitting never shifts the node positions.
// Trilinear shape functions, corner a = (a0, a1, a2) in {0,1}^3 of the cell containing x:
//   S_a(x) = prod_d (1 - xi_d)^(1 - a_d) xi_d^(a_d),  dS_a/dx_d = (dS_a/dxi_d) / h.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "grid/index.hpp"

namespace hibmpm {

/// The 8 weights and gradients of one point: node(c) = base + corner_offset(c).
struct Stencil {
  long base = 0;
  Vec3 xi = Vec3::Zero();  ///< local coordinates in the cell, in [0, 1)^3
  std::array<double, 8> w{};
  std::array<Vec3, 8> dw{};
};

class BackgroundGrid {
 public:
  /// Re-fits the grid to the points (box of x plus pad cells) and zeroes all nodal arrays.
  void fit(const std::vector<Vec3>& x, double h, int pad, const Vec3& anchor) {
    h_ = h;
    Vec3 lo = x.empty() ? anchor : x[0], hi = lo;
    for (const Vec3& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    for (int d = 0; d < 3; ++d) {
      const long i0 = long(std::floor((lo[d] - anchor[d]) / h)) - pad;
      const long i1 = long(std::floor((hi[d] - anchor[d]) / h)) + 1 + pad;
      origin_[d] = anchor[d] + double(i0) * h;
      n_[d] = int(i1 - i0 + 1);
    }
    const std::size_t N = std::size_t(n_[0]) * n_[1] * n_[2];
    mass.assign(N, 0.0);
    momentum.assign(N, Vec3::Zero());
    force.assign(N, Vec3::Zero());
    velocity.assign(N, Vec3::Zero());
    velocity_L.assign(N, Vec3::Zero());
    displacement.assign(N, Vec3::Zero());
    active.assign(N, 0);
    fixed.assign(N, 0);
  }

  /// Trilinear weights and gradients of the cell containing x.
  Stencil stencil(const Vec3& x) const {
    Stencil s;
    const Vec3 q = (x - origin_) / h_;
    int i[3];
    for (int d = 0; d < 3; ++d) {
      i[d] = int(std::floor(q[d]));
      s.xi[d] = q[d] - i[d];
    }
    s.base = node(i[0], i[1], i[2]);
    const Vec3 one_minus = Vec3::Ones() - s.xi;
    for (int c = 0; c < 8; ++c) {
      const int a0 = c & 1, a1 = (c >> 1) & 1, a2 = (c >> 2) & 1;
      const double s0 = a0 ? s.xi[0] : one_minus[0];
      const double s1 = a1 ? s.xi[1] : one_minus[1];
      const double s2 = a2 ? s.xi[2] : one_minus[2];
      s.w[c] = s0 * s1 * s2;
      s.dw[c] = Vec3((a0 ? 1.0 : -1.0) * s1 * s2, (a1 ? 1.0 : -1.0) * s0 * s2, (a2 ? 1.0 : -1.0) * s0 * s1) / h_;
    }
    return s;
  }
  /// Linear node index offset of corner c = a0 + 2 a1 + 4 a2 from the cell's base node.
  long corner_offset(int c) const { return (c & 1) + ((c >> 1) & 1) * long(n_[0]) + ((c >> 2) & 1) * long(n_[0]) * n_[1]; }
  /// x_node - x_point of corner c, from the local coordinates: h (a - xi).
  Vec3 corner_minus_point(const Stencil& s, int c) const {
    return h_ * (Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1) - s.xi);
  }
  long node(int i, int j, int k) const { return i + long(n_[0]) * (j + long(n_[1]) * k); }
  Vec3 node_position(long id) const {
    const long i = id % n_[0], j = (id / n_[0]) % n_[1], k = id / (long(n_[0]) * n_[1]);
    return origin_ + h_ * Vec3(double(i), double(j), double(k));
  }
  std::size_t size() const { return mass.size(); }
  double h() const { return h_; }
  const Vec3& origin() const { return origin_; }
  const Int3& nodes() const { return n_; }

  // Nodal arrays (structure of arrays), all of size().
  std::vector<double> mass;         ///< m_i, step (1)
  std::vector<Vec3> momentum;       ///< p_i = m_i v_i, step (2)
  std::vector<Vec3> force;          ///< f_int + f_ext, steps (3)-(4)
  std::vector<Vec3> velocity;       ///< v_i (0 below the mass cutoff)
  std::vector<Vec3> velocity_L;     ///< v_i^L after step (5)
  std::vector<Vec3> displacement;   ///< Delta u_i, step (8)
  std::vector<std::uint8_t> active; ///< m_i above the cutoff
  std::vector<std::uint8_t> fixed;  ///< touched by a fixed material point (p^L = 0)

 private:
  double h_ = 1.0;
  Vec3 origin_ = Vec3::Zero();
  Int3 n_{0, 0, 0};
};

}  // namespace hibmpm
