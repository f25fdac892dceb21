// The thread slabs of a box: every plane in exactly one, and sums that are the same in every bit
// whatever the number of threads.
#include <gtest/gtest.h>

#include <vector>

#include "grid/threads.hpp"

namespace hibmpm {
namespace {

TEST(ThreadSlabs, CoverEveryPlaneOnceAndSumsDoNotDependOnTheThreadCount) {
  const Box b{{0, 0, 3}, {40, 30, 40}};  // 37 planes, 44400 nodes: threaded
  std::vector<double> sums;
  for (int threads : {1, 2, 3}) {
    const ScopedThreadCount count(threads);
    std::vector<int> visits(std::size_t(b.extent(2)), 0);
    for_plane_slabs(b, [&](int k0, int k1) {
      for (int k = k0; k < k1; ++k) ++visits[std::size_t(k - b.lo[2])];  // slabs are disjoint
    });
    for (int v : visits) EXPECT_EQ(v, 1) << threads << " threads";
    sums.push_back(sum_over_rows(b, [&](int j, int k) {
      double s = 0.0;
      for (int i = b.lo[0]; i < b.hi[0]; ++i) s += 1.0 / (1.0 + i + 7.0 * j + 0.3 * k * k);
      return s;
    }));
  }
  EXPECT_EQ(sums[0], sums[1]);
  EXPECT_EQ(sums[0], sums[2]);
}

}  // namespace
}  // namespace hibmpm
