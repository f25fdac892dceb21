#pragma once
// The time history of a ramped load (an inflating pressure, a membrane's volume stretch): from 0
// at t = 0 to 1 at t = time, at a constant rate, or with the rate rising smoothly from 0 over the
// first `onset` seconds. A linear ramp starts the loaded body impulsively: a heavy membrane then
// rings for several steps (docs/fsi.md, "Inflation").

namespace hibmpm {

struct LoadRamp {
  double time = 0.0;   ///< when the load is reached; 0 = applied at once
  double onset = 0.0;  ///< rise time of the rate, at most `time`; 0 = linear
  /// The fraction of the load at time t: rate r (u) = 3u^2 - 2u^3 over the onset, u = t / onset,
  /// so the acceleration is continuous and zero at both ends of the onset, constant after it.
  double fraction(double t) const;
};

}  // namespace hibmpm
