#include "cdds/deploy/guard_odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cdds::deploy;

namespace {

TEST(GuardOdometry, BeforeAnyCommandItMovesByTheMeanOfTwoMeasuredSpeeds) {
  GuardOdometry o(ChairModel{}, 0.1, false);
  EXPECT_FALSE(o.started());
  o.observe(0.2, 0);  // the first call only records the speeds
  EXPECT_TRUE(o.started());
  EXPECT_EQ(o.pose().x, 0.0);
  o.observe(0.4, 0);
  EXPECT_NEAR(o.pose().x, 0.03, 1e-12);  // (0.2 + 0.4) / 2 * 0.1 s
  EXPECT_NEAR(o.driven(), 0.03, 1e-12);
  EXPECT_EQ(o.v(), 0.4);
  o.clear();
  EXPECT_FALSE(o.started());
  EXPECT_EQ(o.pose().x, 0.0);
  EXPECT_EQ(o.driven(), 0.0);
}

TEST(GuardOdometry, TheNetDistanceDrivenForwardNeverGoesBelowZero) {
  GuardOdometry o(ChairModel{}, 0.1, false);
  o.observe(-0.3, 0);
  for (int k = 0; k < 5; ++k) o.observe(-0.3, 0);
  EXPECT_NEAR(o.pose().x, -0.15, 1e-12);
  EXPECT_EQ(o.driven(), 0.0);
  for (int k = 0; k < 5; ++k) o.observe(0.3, 0);
  EXPECT_NEAR(o.driven(), 0.12, 1e-12);  // 0.0 + 4 x 0.03 (the first period averages -0.3, 0.3)
}

TEST(GuardOdometry, AfterACommandItFollowsTheMotorsTowardItAndEndsAtTheMeasuredSpeeds) {
  // Measured at rest, then at 0.1 m/s after a command of 1 m/s: the motors would have gone
  // further; the correction ends the wheels at the measurement, so the step is between a
  // period at 0 and a period at 0.1 m/s.
  GuardOdometry o(ChairModel{}, 0.1, false);
  o.observe(0, 0);
  o.commanded(1.0, 0);
  o.observe(0.1, 0);
  EXPECT_GT(o.pose().x, 0.0);
  EXPECT_LT(o.pose().x, 0.01);
  EXPECT_EQ(o.pose().y, 0.0);
  // sent() replaces the command followed, but only once there is one.
  GuardOdometry fresh(ChairModel{}, 0.1, false);
  fresh.sent(1.0, 0);
  fresh.observe(0.2, 0);
  fresh.observe(0.2, 0);
  EXPECT_NEAR(fresh.pose().x, 0.02, 1e-12);  // still the mean of the speeds
}

TEST(GuardOdometry, APoseBackInTimeIsBetweenTwoCallsPosesAndNoOlderThanTheHistory) {
  GuardOdometry o(ChairModel{}, 0.1, false);
  for (int k = 0; k < 4; ++k) o.observe(1.0, 0);  // x = 0, 0.1, 0.2, 0.3
  EXPECT_NEAR(o.pose_back(0).x, 0.3, 1e-12);
  EXPECT_NEAR(o.pose_back(1).x, 0.2, 1e-12);
  EXPECT_NEAR(o.pose_back(1.5).x, 0.15, 1e-12);
  EXPECT_NEAR(o.pose_back(3).x, 0.0, 1e-12);
  EXPECT_NEAR(o.pose_back(7).x, 0.0, 1e-12);  // the run's first pose is the oldest there is
  for (int k = 0; k < 30; ++k) o.observe(1.0, 0);
  EXPECT_NEAR(o.pose_back(kMaxScanLatency).x, o.pose().x - kMaxScanLatency * 0.1, 1e-9);
}

TEST(GuardOdometry, ItsSensitivityToAForwardScaleErrorIsTheDistanceDriven) {
  // Straight on, a relative error e of the forward speed moves the pose by e times the path.
  GuardOdometry o(ChairModel{}, 0.1, true);
  for (int k = 0; k < 11; ++k) o.observe(0.5, 0);
  EXPECT_NEAR(o.sensitivity().v_x, 0.5, 1e-12);
  EXPECT_NEAR(o.sensitivity().v_y, 0.0, 1e-12);
  EXPECT_EQ(o.sensitivity().w_theta, 0.0);
  // Turning on the spot, a rotational error e turns it by e times the angle.
  GuardOdometry turn(ChairModel{}, 0.1, true);
  for (int k = 0; k < 11; ++k) turn.observe(0, 0.5);
  EXPECT_NEAR(turn.sensitivity().w_theta, 0.5, 1e-12);
  // Without tracking it stays zero.
  GuardOdometry off(ChairModel{}, 0.1, false);
  for (int k = 0; k < 11; ++k) off.observe(0.5, 0);
  EXPECT_EQ(off.sensitivity().v_x, 0.0);
}

}  // namespace
