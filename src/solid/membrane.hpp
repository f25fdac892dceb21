#pragma once
// Membrane (thin-shell, no bending) laws and their discrete internal forces (paper steps 3a-3c,
// NUMERICS §3.4).
//
// Convention (STANDARD, NUMERICS §3.4 item 3): the Mooney-Rivlin membrane is the incompressible
// 3-D law W = c1 (I1 - 3) + c2 (I2 - 3) per reference volume, integrated over the thickness h0.
// The paper's c1, c2 are half of these (its c1 = 20, c2 = 10 are c1 = 40, c2 = 20 here), and its
// step (3b) tension 4 h0 (...) becomes the standard T = 2 h0 (1 - l^-6)(c1 + c2 l^2).
//
// A law is a value type with pk2(C): the 2x2 second Piola-Kirchhoff membrane stress (force per
// reference length) from the 2x2 right Cauchy-Green tensor C of the mid-surface.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <vector>

#include "solid/surface.hpp"

namespace hibmpm {

using Mat2 = Eigen::Matrix2d;
using Mat32 = Eigen::Matrix<double, 3, 2>;

/// Incompressible Mooney-Rivlin membrane, lambda3 = 1/(l1 l2):
/// Ws = h0 [c1 (trC + 1/detC - 3) + c2 (detC + trC/detC - 3)],
/// S = 2 h0 [c1 (I - C^-1/detC) + c2 (detC C^-1 + I/detC - (trC/detC) C^-1)].
struct MembraneMooneyRivlin {
  double c1 = 0.0;
  double c2 = 0.0;
  double h0 = 0.0;

  Mat2 pk2(const Mat2& C) const;
  double energy(const Mat2& C) const;  ///< per reference area
  /// Cauchy tension (force per current length) under equibiaxial stretch l: 2 h0 (1 - l^-6)(c1 + c2 l^2).
  double equibiaxial_tension(double l) const;
  /// Small-strain area-dilation modulus K_s = 6 h0 (c1 + c2) (NUMERICS §3.6).
  double area_modulus() const { return 6.0 * h0 * (c1 + c2); }
};

/// Neo-Hookean capsule law (paper §5.4): Ws = (Eh/6)(trC + 1/detC - 3), S = (Eh/3)(I - C^-1/detC).
struct MembraneNeoHookean {
  double Eh = 0.0;

  Mat2 pk2(const Mat2& C) const;
  double energy(const Mat2& C) const;
  /// Equibiaxial Cauchy tension (Eh / (3 l^2)) (l^2 - l^-4).
  double equibiaxial_tension(double l) const;
  double area_modulus() const { return Eh; }
};

/// Resolution B: constant-strain-triangle membrane. Per triangle the reference edge matrix Dm
/// (2x2, in the triangle's own in-plane frame) and reference area A0; F = Ds Dm^-1 (3x2),
/// C = F^T F, P = F S, nodal forces [f1 f2] = -A0 P Dm^-T, f0 = -(f1 + f2).
class TriangleMembrane {
 public:
  TriangleMembrane() = default;
  explicit TriangleMembrane(const SurfaceMesh& reference);

  /// Adds the internal (elastic) force of every triangle to f (size = number of vertices).
  template <class Law>
  void add_forces(const Law& law, const std::vector<Vec3>& x, std::vector<Vec3>& f) const;
  /// Total elastic energy sum A0 Ws(C).
  template <class Law>
  double energy(const Law& law, const std::vector<Vec3>& x) const;
  /// Membrane deformation gradient (3x2) of triangle t.
  Mat32 deformation_gradient(int t, const std::vector<Vec3>& x) const {
    const Tri& v = tris_[t];
    Mat32 Ds;
    Ds.col(0) = x[v[1]] - x[v[0]];
    Ds.col(1) = x[v[2]] - x[v[0]];
    return Ds * dm_inv_[t];
  }
  const std::vector<Tri>& triangles() const { return tris_; }
  double reference_area(int t) const { return a0_[t]; }

 private:
  std::vector<Tri> tris_;
  std::vector<Mat2> dm_inv_;
  std::vector<double> a0_;
};

/// Resolution A: the paper's edge model (3a-3c) made dimensionally consistent with cotangent
/// widths: f_s = sum_k T(lambda_k) (cot a_k + cot b_k)/2 (x_k - x_s), lambda_k = |x_k - x_s| / L0_k,
/// T the equibiaxial Mooney-Rivlin tension. For uniform T this is exactly -T grad(area).
/// Valid for (near) equibiaxial states only (inflation test); under shear it is mesh-dependent.
class EdgeMembrane {
 public:
  EdgeMembrane() = default;
  explicit EdgeMembrane(const SurfaceMesh& reference);

  void add_forces(const MembraneMooneyRivlin& law, const std::vector<Vec3>& x, std::vector<Vec3>& f) const;
  std::size_t edge_count() const { return edges_.size(); }

 private:
  struct Edge {
    int a, b;  // the edge
    int c, d;  // the vertices opposite it (d = -1 on an open boundary)
    double L0;
  };
  std::vector<Edge> edges_;
};

// ---- templates -------------------------------------------------------------------------------

template <class Law>
void TriangleMembrane::add_forces(const Law& law, const std::vector<Vec3>& x, std::vector<Vec3>& f) const {
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const Mat32 F = deformation_gradient(int(t), x);
    const Mat2 S = law.pk2(F.transpose() * F);
    const Mat32 H = -a0_[t] * (F * S) * dm_inv_[t].transpose();
    const Tri& v = tris_[t];
    f[v[1]] += H.col(0);
    f[v[2]] += H.col(1);
    f[v[0]] -= H.col(0) + H.col(1);
  }
}

template <class Law>
double TriangleMembrane::energy(const Law& law, const std::vector<Vec3>& x) const {
  double e = 0.0;
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const Mat32 F = deformation_gradient(int(t), x);
    e += a0_[t] * law.energy(F.transpose() * F);
  }
  return e;
}

}  // namespace hibmpm
