#pragma once
// Physical-time discretisation (NUMERICS §1.6.1): BDF2 with variable step,
// BDF1 on the first step. dQ/dt ~ a0 Q^{n+1} + a1 Q^n + a2 Q^{n-1}.
#include <limits>

namespace hibmpm {

struct BdfCoefficients {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0;
  bool steady() const { return a0 == 0.0; }
};

// NUMERICS §1.6.1 variable-step BDF2 (omega = dt / dt_prev); BDF1 if dt_prev <= 0.
inline BdfCoefficients bdf_coefficients(double dt, double dt_prev) {
  if (dt_prev <= 0.0) return {1.0 / dt, -1.0 / dt, 0.0};
  const double w = dt / dt_prev;
  return {(1.0 + 2.0 * w) / ((1.0 + w) * dt), -(1.0 + w) / dt, w * w / ((1.0 + w) * dt)};
}

}  // namespace hibmpm
