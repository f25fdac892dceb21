#pragma once
// Interface quasi-Newton with an inverse Jacobian from a least-squares model, IQN-ILS (Degroote,
// Bathe & Vierendeels 2009; NUMERICS §4.3): the sub-iterations of a strongly coupled step solve
// the fixed point x = G(x) on the stacked interface load. Aitken's single factor can damp one
// unstable mode of the fixed-point map; a membrane has one per shape mode the fluid's added mass
// destabilises. IQN-ILS learns their span from the iterates of the step: with the differences
// of the residuals r = G(x) - x in the columns of V and those of the outputs G(x) in W,
//   c = argmin |V c + r_k|,   x_{k+1} = G(x_k) + W c,
// a secant update of the inverse Jacobian of r on the subspace the step has explored (and the
// relaxed step x_k + omega r_k before there is any). For a linear map of n unknowns it is exact
// after at most n + 1 iterations (like GMRES).
#include <vector>

namespace hibmpm {

class InterfaceQuasiNewton {
 public:
  explicit InterfaceQuasiNewton(double omega0 = 0.5) : omega0_(omega0) {}
  /// Forgets the iterates (a new physical step).
  void restart();
  /// The next iterate from x and its image G(x).
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& gx);
  /// Columns in use (at most the iterations of the step minus one, fewer after filtering).
  int columns() const { return int(dr_.size()); }

 private:
  double omega0_;
  std::vector<double> r_prev_, g_prev_;
  std::vector<std::vector<double>> dr_, dg_;  // newest last
};

}  // namespace hibmpm
