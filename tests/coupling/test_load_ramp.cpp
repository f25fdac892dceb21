#include "coupling/load_ramp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hibmpm {
namespace {

// Central differences of the fraction: its rate and acceleration.
double rate(const LoadRamp& r, double t, double e = 1e-5) {
  return (r.fraction(t + e) - r.fraction(t - e)) / (2.0 * e);
}
double acceleration(const LoadRamp& r, double t, double e = 1e-4) {
  return (r.fraction(t + e) - 2.0 * r.fraction(t) + r.fraction(t - e)) / (e * e);
}

TEST(LoadRamp, WithoutOnsetItIsLinearAndWithoutTimeTheLoadIsThereAtOnce) {
  const LoadRamp linear{4.0};
  for (double t : {0.0, 0.5, 1.0, 2.5, 4.0}) EXPECT_DOUBLE_EQ(linear.fraction(t), t / 4.0);
  EXPECT_DOUBLE_EQ(linear.fraction(7.0), 1.0);
  EXPECT_DOUBLE_EQ(LoadRamp{}.fraction(0.0), 1.0);
}

// The rate rises as 3u^2 - 2u^3 over the onset: zero rate and acceleration at t = 0, the rate
// and acceleration continuous where the onset ends, the constant rate 1 / (time - onset / 2)
// after it, and the full load at `time`.
TEST(LoadRamp, TheSmoothOnsetStartsAtRestAndJoinsTheLinearRampWithContinuousRateAndAcceleration) {
  const LoadRamp r{10.0, 2.0};
  const double linear_rate = 1.0 / 9.0;
  EXPECT_DOUBLE_EQ(r.fraction(0.0), 0.0);
  EXPECT_NEAR(rate(r, 1e-3), 0.0, 1e-6);
  EXPECT_NEAR(acceleration(r, 1e-3), 0.0, 1e-3);
  EXPECT_NEAR(rate(r, 1.0), 0.5 * linear_rate, 1e-9);  // half way up the rate at half the onset
  EXPECT_NEAR(rate(r, 2.0), linear_rate, 1e-8);
  EXPECT_NEAR(acceleration(r, 2.0 - 1e-3), 0.0, 1e-3);
  EXPECT_NEAR(acceleration(r, 2.0 + 1e-3), 0.0, 1e-3);
  // The largest acceleration, 1.5 rate / onset, in the onset's middle.
  EXPECT_NEAR(acceleration(r, 1.0), 1.5 * linear_rate / 2.0, 1e-5);
  EXPECT_NEAR(r.fraction(2.0), linear_rate * 1.0, 1e-15);
  EXPECT_NEAR(r.fraction(6.0), linear_rate * 5.0, 1e-15);
  EXPECT_DOUBLE_EQ(r.fraction(10.0), 1.0);
  EXPECT_DOUBLE_EQ(r.fraction(12.0), 1.0);
  for (double t = 0.0; t < 10.0; t += 0.01) EXPECT_LE(r.fraction(t), r.fraction(t + 0.01));
}

// An onset as long as the ramp: the rate rises over the whole of it and the load is reached
// with the rate at its largest, 2 / time.
TEST(LoadRamp, AnOnsetAsLongAsTheRampReachesTheLoadAtTwiceTheMeanRate) {
  const LoadRamp r{3.0, 3.0};
  EXPECT_NEAR(r.fraction(3.0 - 1e-12), 1.0, 1e-9);
  EXPECT_NEAR(rate(r, 3.0 - 1e-4, 1e-5), 2.0 / 3.0, 1e-4);
}

}  // namespace
}  // namespace hibmpm
