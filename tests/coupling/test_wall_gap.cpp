// The wall-gap stop: the box a body sweeps in its next step against the margin.
#include <gtest/gtest.h>

#include "coupling/wall_gap.hpp"

using namespace hibmpm;

namespace {
// A unit cube of vertices [0, 1]^3 shifted up by z0, all moving at velocity u.
std::pair<std::vector<Vec3>, std::vector<Vec3>> cube(double z0, const Vec3& u) {
  std::vector<Vec3> x, v;
  for (int i = 0; i < 8; ++i) {
    x.emplace_back(i & 1, (i >> 1) & 1, ((i >> 2) & 1) + z0);
    v.push_back(u);
  }
  return {x, v};
}
const Aabb kDomain{Vec3(-5, -5, 0), Vec3(6, 6, 20)};
}  // namespace

TEST(WallGap, TheSweptBoxReachesAcrossTheStep) {
  const auto [x, v] = cube(4.0, Vec3(0.0, 0.0, -2.0));
  const Aabb b = swept_box(x, v, 0.5);
  EXPECT_DOUBLE_EQ(b.lo.z(), 3.0);
  EXPECT_DOUBLE_EQ(b.hi.z(), 5.0);
  EXPECT_DOUBLE_EQ(b.lo.x(), 0.0);
  EXPECT_DOUBLE_EQ(b.hi.x(), 1.0);
}

TEST(WallGap, ABodyThatWouldCrossTheMarginInItsNextStepStopsNow) {
  // 4 above the floor, margin 3: at rest it may go on; falling at 2 per unit time it may go on
  // with dt 0.4 (gap 3.2 after the step) and stops with dt 0.6 (gap 2.8).
  const auto [x, rest] = cube(4.0, Vec3::Zero());
  EXPECT_FALSE(within_gap(swept_box(x, rest, 0.6), kDomain, 3.0));
  const auto [y, falling] = cube(4.0, Vec3(0.0, 0.0, -2.0));
  EXPECT_FALSE(within_gap(swept_box(y, falling, 0.4), kDomain, 3.0));
  EXPECT_TRUE(within_gap(swept_box(y, falling, 0.6), kDomain, 3.0));
  // Rising away from the floor does not stop it; towards the side face x = 6 does.
  const auto [z, rising] = cube(4.0, Vec3(0.0, 0.0, 2.0));
  EXPECT_FALSE(within_gap(swept_box(z, rising, 0.6), kDomain, 3.0));
  const auto [s, sideways] = cube(4.0, Vec3(5.0, 0.0, 0.0));
  EXPECT_TRUE(within_gap(swept_box(s, sideways, 0.5), kDomain, 3.0));
  EXPECT_FALSE(within_gap(swept_box(s, sideways, 0.3), kDomain, 3.0));
}
