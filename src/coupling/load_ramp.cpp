#include "coupling/load_ramp.hpp"

#include <algorithm>

namespace hibmpm {

double LoadRamp::fraction(double t) const {
  if (!(time > 0.0) || t >= time) return 1.0;
  if (t <= 0.0) return 0.0;
  const double a = std::clamp(onset, 0.0, time);
  const double rate = 1.0 / (time - 0.5 * a);  // the integral of r over the onset is a / 2
  if (t >= a) return rate * (t - 0.5 * a);
  const double u = t / a;
  return rate * a * u * u * u * (1.0 - 0.5 * u);
}

}  // namespace hibmpm
