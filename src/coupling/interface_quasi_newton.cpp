#include "coupling/interface_quasi_newton.hpp"

#include <cmath>
#include <stdexcept>

namespace hibmpm {

namespace {
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
}  // namespace

void InterfaceQuasiNewton::restart() {
  r_prev_.clear(), g_prev_.clear();
  dr_.clear(), dg_.clear();
}

std::vector<double> InterfaceQuasiNewton::next(const std::vector<double>& x, const std::vector<double>& gx) {
  const std::size_t n = x.size();
  if (gx.size() != n) throw std::invalid_argument("InterfaceQuasiNewton: x and G(x) differ in size");
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = gx[i] - x[i];
  if (!r_prev_.empty()) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = r[i] - r_prev_[i], b[i] = gx[i] - g_prev_[i];
    dr_.push_back(std::move(a)), dg_.push_back(std::move(b));
  }
  r_prev_ = r, g_prev_ = gx;
  std::vector<double> out(n);
  if (dr_.empty()) {
    for (std::size_t i = 0; i < n; ++i) out[i] = x[i] + omega0_ * r[i];
    return out;
  }
  // QR of V by modified Gram-Schmidt, newest column first, with the filter of Haelterman et al.
  // (2016): a column whose part orthogonal to the newer ones is below 1e-10 of its length
  // repeats them (more columns than unknowns, or a stalled iteration) and is dropped for good.
  const int m = int(dr_.size());
  std::vector<std::vector<double>> q;
  std::vector<std::vector<double>> R;  // R[a][b], a <= b, over the kept columns
  std::vector<int> kept;
  for (int j = m - 1; j >= 0; --j) {
    std::vector<double> v = dr_[j];
    const double length = std::sqrt(dot(v, v));
    std::vector<double> rcol(q.size() + 1, 0.0);
    for (std::size_t a = 0; a < q.size(); ++a) {
      rcol[a] = dot(q[a], v);
      for (std::size_t i = 0; i < n; ++i) v[i] -= rcol[a] * q[a][i];
    }
    const double rest = std::sqrt(dot(v, v));
    if (!(rest > 1e-10 * length)) {
      dr_.erase(dr_.begin() + j), dg_.erase(dg_.begin() + j);
      for (int& k : kept) k -= k > j;
      continue;
    }
    for (double& e : v) e /= rest;
    rcol.back() = rest;
    q.push_back(std::move(v));
    R.push_back(std::move(rcol));  // column of R for this kept column
    kept.push_back(j);
  }
  // c = -R^-1 Q^T r: back substitution over the kept columns (R is upper triangular in the
  // order they were kept).
  const std::size_t k = q.size();
  std::vector<double> c(k, 0.0);
  for (std::size_t a = k; a-- > 0;) {
    double s = -dot(q[a], r);
    for (std::size_t b = a + 1; b < k; ++b) s -= R[b][a] * c[b];
    c[a] = s / R[a][a];
  }
  out = gx;
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t i = 0; i < n; ++i) out[i] += c[a] * dg_[kept[a]][i];
  return out;
}

}  // namespace hibmpm
