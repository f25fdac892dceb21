#pragma once
// Material points of one solid body (paper §3.2, NUMERICS §3.1), structure of arrays.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "grid/index.hpp"
#include "solid/surface.hpp"

namespace hibmpm {

using Mat3 = Eigen::Matrix3d;

struct MaterialPoints {
  std::vector<Vec3> x;             ///< position
  std::vector<Vec3> v;             ///< velocity
  std::vector<double> m;           ///< mass (constant)
  std::vector<double> V0;          ///< reference volume (membranes: lumped reference area)
  std::vector<Mat3> F;             ///< total deformation gradient F_{s,0}
  std::vector<Mat3> sigma;         ///< Cauchy stress
  std::vector<Mat3> E;             ///< Green-Lagrange strain (step 11, output only)
  std::vector<Mat3> B;             ///< APIC affine matrix B_s = sum_i S_i v_i^L (x_i - x_s)^T (APIC only)
  std::vector<Vec3> f_ext;         ///< external force per point (surface traction x area), set by the caller
  std::vector<std::uint8_t> fixed; ///< 1: the point does not move (and fixes its grid nodes)

  std::size_t size() const { return x.size(); }
  /// Appends a point at rest with F = I, zero stress.
  void add(const Vec3& pos, double mass, double volume);
};

double total_mass(const MaterialPoints& p);
Vec3 linear_momentum(const MaterialPoints& p);
/// sum m x (x) v about `about` (no APIC affine part; see MpmSolver::angular_momentum).
Vec3 angular_momentum(const MaterialPoints& p, const Vec3& about = Vec3::Zero());
double kinetic_energy(const MaterialPoints& p);

/// Volumetric body from a closed, outward-oriented surface (NUMERICS §3.1 REC): points on the
/// lattice origin + (i + 1/2) spacing whose centre is inside; each point owns the part of its
/// lattice cube inside the surface (inside = parity of vertical-ray crossings; cells cut by the
/// surface are sub-sampled n^3 times, and an
/// inside sample whose own cell centre is outside goes to the nearest inside point), so
/// V0_s is its own volume share and m_s = rho0 V0_s.
MaterialPoints fill_volume(const SurfaceMesh& surface, double spacing, double rho0,
                           const Vec3& lattice_origin = Vec3::Zero(), int subsamples = 4);

/// Makes the surface vertices material points of a volumetric body (the paper's surface MPs,
/// §3.2), so that surface loads (f_ext per vertex) enter the MPM where they act. Vertex v becomes
/// point first + v (the returned index). Each takes the volume share depth * A_v (A_v its lumped
/// area) from the nearest existing point, at most half of that point's volume, with the mass in
/// proportion: total mass and volume are unchanged.
std::size_t add_surface_points(MaterialPoints& p, const SurfaceMesh& surface, double depth);

}  // namespace hibmpm
