#pragma once
// Index boxes of the structured grid (global node indices, half-open ranges).
#include <Eigen/Core>
#include <Eigen/Geometry>  // Vec3::cross
#include <array>

namespace hibmpm {

using Vec3 = Eigen::Vector3d;
using Int3 = std::array<int, 3>;

struct Box {
  Int3 lo{0, 0, 0};  // first index per direction
  Int3 hi{0, 0, 0};  // one past the last index per direction
  int extent(int d) const { return hi[d] - lo[d]; }
  long long count() const { return 1LL * extent(0) * extent(1) * extent(2); }
  bool contains(int i, int j, int k) const {
    return i >= lo[0] && i < hi[0] && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2];
  }
  /// The box shrunk by `lo_by` at the low and `hi_by` at the high end in every direction.
  Box shrunk(int lo_by, int hi_by) const {
    return {{lo[0] + lo_by, lo[1] + lo_by, lo[2] + lo_by}, {hi[0] - hi_by, hi[1] - hi_by, hi[2] - hi_by}};
  }
};

/// Calls f(i, j, k) over a box, i fastest (the memory order of fields).
template <class F>
inline void for_each(const Box& b, F&& f) {
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j)
      for (int i = b.lo[0]; i < b.hi[0]; ++i) f(i, j, k);
}

}  // namespace hibmpm
