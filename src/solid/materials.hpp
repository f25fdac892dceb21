#pragma once
// Volumetric hyperelastic laws for the MPM solid (paper Eq. 8-9, NUMERICS §3.5).
//
// Convention (STANDARD Mooney-Rivlin, NUMERICS §3.4 item 3):
//   W(F) = c1 (J1 - 3) + c2 (J2 - 3) + (k/2) (J - 1)^2,
//   J = det F, Bbar = J^{-2/3} F F^T, J1 = tr Bbar, J2 = ((tr Bbar)^2 - tr(Bbar^2)) / 2.
// The paper's c1, c2 are HALF of these (c_std = 2 c_paper): its c1 = 20, c2 = 10 are c1 = 40, c2 = 20 here.
// Small-strain limit: shear modulus mu0 = 2 (c1 + c2), bulk modulus k.
// A material is a plain value type; it knows nothing about grids or points.
#include <Eigen/Core>
#include <Eigen/LU>

namespace hibmpm {

using Mat3 = Eigen::Matrix3d;

/// Compressible (penalty) Mooney-Rivlin law, NUMERICS §3.5 boxed formula.
struct MooneyRivlin {
  double c1 = 0.0;  ///< standard convention, see the file header
  double c2 = 0.0;  ///< standard convention
  double k = 0.0;   ///< bulk modulus of the k(J-1) volumetric term

  /// sigma = (2/J)[(c1 + c2 J1) Bbar - c2 Bbar^2 - (c1 J1 + 2 c2 J2)/3 I] + k (J-1) I.
  Mat3 cauchy_stress(const Mat3& F) const;
  /// Strain energy per reference volume W(F).
  double energy(const Mat3& F) const;
  double shear_modulus() const { return 2.0 * (c1 + c2); }
  double bulk_modulus() const { return k; }
  /// Small-strain P-wave modulus k + 4/3 mu0 (sets the explicit time step, NUMERICS §3.6).
  double p_wave_modulus() const { return k + 4.0 / 3.0 * shear_modulus(); }
};

/// Compressible neo-Hookean law (paper Eq. 9): Mooney-Rivlin with c2 = 0,
/// sigma = (2 c1 / J) dev(Bbar) + k (J-1) I, W = c1 (J1 - 3) + (k/2)(J-1)^2.
struct NeoHookean {
  double c1 = 0.0;  ///< mu0 / 2
  double k = 0.0;

  Mat3 cauchy_stress(const Mat3& F) const;
  double energy(const Mat3& F) const;
  double shear_modulus() const { return 2.0 * c1; }
  double bulk_modulus() const { return k; }
  double p_wave_modulus() const { return k + 4.0 / 3.0 * shear_modulus(); }
};

/// Neo-Hookean parameters from the small-strain Young's modulus and Poisson ratio.
NeoHookean neo_hookean_from_young(double E, double nu);

}  // namespace hibmpm
