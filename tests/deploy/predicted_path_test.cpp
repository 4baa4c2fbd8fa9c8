#include "cdds/deploy/predicted_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cdds::deploy;

namespace {

PredictedPath make_path(double horizon = 0.1, double margin = 0.03) {
  GuardSpec spec;
  spec.horizon = horizon;
  spec.margin = margin;
  return PredictedPath(ChairModel{}, GuardContext{}, spec);
}

TEST(PredictedPath, AStopFromRestStaysWhereItIsForTheHorizon) {
  PredictedPath p = make_path();
  const int n = p.predict(0, 0, 0, 0);
  EXPECT_EQ(n, 4);  // one pose per motor update of the 0.1 s horizon, then at rest: done
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(p.x(k), 0.0);
    EXPECT_EQ(p.y(k), 0.0);
    EXPECT_EQ(p.theta(k), 0.0);
  }
}

TEST(PredictedPath, AStraightCommandGoesAheadThenBrakesToAStop) {
  PredictedPath p = make_path();
  const int n = p.predict(0.5, 0, 0.5, 0);
  ASSERT_GT(n, 10);
  double worst_step = 0;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(p.y(k), 0.0);
    EXPECT_EQ(p.theta(k), 0.0);
    if (k > 0) {
      EXPECT_GE(p.x(k), p.x(k - 1));
      worst_step = std::max(worst_step, p.x(k) - p.x(k - 1));
    }
  }
  // Held 0.1 s at 0.5 m/s, then braked at 6 rad/s^2 of the wheels (1.62 m/s^2) behind a lag:
  // 5 cm plus about 8 cm of braking, plus the lag's.
  EXPECT_GT(p.x(n - 1), 0.12);
  EXPECT_LT(p.x(n - 1), 0.30);
  EXPECT_LE(worst_step, 0.5 * 0.03 + 1e-12);  // at most half the margin between two samples
  // Its bounding box holds every pose.
  double lo_x, hi_x, lo_y, hi_y;
  p.box(0, n, &lo_x, &hi_x, &lo_y, &hi_y);
  EXPECT_EQ(lo_x, p.x(0));
  EXPECT_EQ(hi_x, p.x(n - 1));
  EXPECT_EQ(lo_y, 0.0);
  EXPECT_EQ(hi_y, 0.0);
}

TEST(PredictedPath, ATurnOnTheSpotTurnsWithoutMovingO) {
  PredictedPath p = make_path();
  const int n = p.predict(0, 1.0, 0, 0);
  ASSERT_GT(n, 4);
  p.trig(n);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(p.x(k), 0.0);
    EXPECT_EQ(p.y(k), 0.0);
    EXPECT_EQ(p.c(k), std::cos(p.theta(k)));
    EXPECT_EQ(p.s(k), std::sin(p.theta(k)));
  }
  EXPECT_GT(p.theta(n - 1), 0.0);  // left
  // A longer horizon holds the turn longer.
  PredictedPath longer = make_path(0.5);
  const int m = longer.predict(0, 1.0, 0, 0);
  EXPECT_GT(longer.theta(m - 1), p.theta(n - 1));
}

}  // namespace
