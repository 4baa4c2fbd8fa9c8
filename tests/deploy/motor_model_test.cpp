#include "cdds/deploy/motor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cdds::deploy;

namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MotorModel, WheelReferencesAreEquationsOneAndTwoClampedToTheSpeedLimit) {
  const ChairModel c;  // R 0.27 m, d 0.325 m, 6 rad/s
  double left = 0, right = 0;
  wheel_references(0.5, 0.4, c, &left, &right);
  EXPECT_DOUBLE_EQ(left, (0.5 - 0.4 * 0.325) / 0.27);
  EXPECT_DOUBLE_EQ(right, (0.5 + 0.4 * 0.325) / 0.27);
  wheel_references(0.0, -10.0, c, &left, &right);  // +-12 rad/s asked
  EXPECT_EQ(left, 6.0);
  EXPECT_EQ(right, -6.0);
}

TEST(MotorModel, AWheelLagsTowardItsReferenceWithinTheAccelerationLimit) {
  ChairModel c;
  const MotorStep m(c, 0.025);  // one of 4 updates per 0.1 s period
  EXPECT_TRUE(m.lag);
  EXPECT_DOUBLE_EQ(m.decay, std::exp(-0.025 / 0.15));
  EXPECT_DOUBLE_EQ(m.limit, 6.0 * 0.025);
  // A small step follows the lag; a large one is cut to accel * dt.
  EXPECT_DOUBLE_EQ(respond(1.0, 1.1, m), 1.1 + (1.0 - 1.1) * m.decay);
  EXPECT_DOUBLE_EQ(respond(0.0, 5.0, m), 0.15);
  EXPECT_DOUBLE_EQ(respond(0.0, -5.0, m), -0.15);
  // Without lag the reference is reached at once, within the limits.
  c.motor_tau = 0;
  c.wheel_accel_max = 1000;
  const MotorStep instant(c, 0.025);
  EXPECT_FALSE(instant.lag);
  EXPECT_EQ(respond(0.0, 2.0, instant), 2.0);
  EXPECT_EQ(respond(0.0, 9.0, instant), 6.0);  // the speed limit
}

TEST(MotorModel, AnArcAndItsSubStepsAgreeWhenTheStepsAreSmall) {
  // A quarter circle of radius 1 m (0.5 m/s, 0.5 rad/s for pi s): exactly by integrate, and
  // within a millimetre by 10,000 straight sub-steps.
  double x = 0, y = 0, th = 0;
  integrate(0.5, 0.5, kPi, &x, &y, &th);
  EXPECT_NEAR(x, 1.0, 1e-12);
  EXPECT_NEAR(y, 1.0, 1e-12);
  EXPECT_NEAR(th, kPi / 2, 1e-12);
  double sx = 0, sy = 0, sth = 0;
  const int steps = 10000;
  for (int k = 0; k < steps; ++k)
    move(0.5, 0.5, kPi / steps, std::cos(sth), std::sin(sth), &sx, &sy, &sth);
  EXPECT_NEAR(sx, x, 1e-3);
  EXPECT_NEAR(sy, y, 1e-3);
  EXPECT_NEAR(sth, th, 1e-9);
  // Straight on: no division by a zero turn rate.
  double lx = 0, ly = 0, lth = 0;
  integrate(1.0, 0.0, 2.0, &lx, &ly, &lth);
  EXPECT_DOUBLE_EQ(lx, 2.0);
  EXPECT_EQ(ly, 0.0);
}

}  // namespace
