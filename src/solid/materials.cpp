#include "solid/materials.hpp"

#include <cmath>

namespace hibmpm {

namespace {
// Bbar = J^{-2/3} F F^T and its invariants J1, J2 (NUMERICS §3.5; I2 with the corrected sign).
struct Isochoric {
  double J;
  Mat3 Bbar;
  double J1;
  double J2;
};
Isochoric isochoric(const Mat3& F) {
  Isochoric r;
  r.J = F.determinant();
  r.Bbar = std::pow(r.J, -2.0 / 3.0) * (F * F.transpose());
  r.J1 = r.Bbar.trace();
  r.J2 = 0.5 * (r.J1 * r.J1 - (r.Bbar * r.Bbar).trace());
  return r;
}
}  // namespace

Mat3 MooneyRivlin::cauchy_stress(const Mat3& F) const {
  const Isochoric q = isochoric(F);
  const Mat3 I = Mat3::Identity();
  return (2.0 / q.J) * ((c1 + c2 * q.J1) * q.Bbar - c2 * (q.Bbar * q.Bbar) - (c1 * q.J1 + 2.0 * c2 * q.J2) / 3.0 * I) +
         k * (q.J - 1.0) * I;
}

double MooneyRivlin::energy(const Mat3& F) const {
  const Isochoric q = isochoric(F);
  return c1 * (q.J1 - 3.0) + c2 * (q.J2 - 3.0) + 0.5 * k * (q.J - 1.0) * (q.J - 1.0);
}

Mat3 NeoHookean::cauchy_stress(const Mat3& F) const {
  const Isochoric q = isochoric(F);
  const Mat3 I = Mat3::Identity();
  return (2.0 * c1 / q.J) * (q.Bbar - q.J1 / 3.0 * I) + k * (q.J - 1.0) * I;
}

double NeoHookean::energy(const Mat3& F) const {
  const Isochoric q = isochoric(F);
  return c1 * (q.J1 - 3.0) + 0.5 * k * (q.J - 1.0) * (q.J - 1.0);
}

NeoHookean neo_hookean_from_young(double E, double nu) {
  const double mu = E / (2.0 * (1.0 + nu));
  const double k = E / (3.0 * (1.0 - 2.0 * nu));
  return NeoHookean{0.5 * mu, k};
}

}  // namespace hibmpm
