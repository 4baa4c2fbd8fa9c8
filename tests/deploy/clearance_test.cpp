#include "cdds/deploy/clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

using namespace cdds::deploy;

namespace {

TEST(Clearance, KeepsTheMarginOrHalfOfWhatThereIsButNeverBelowOneCentimetre) {
  EXPECT_EQ(clearance_to_keep(1.0, 0.03), 0.03);
  EXPECT_EQ(clearance_to_keep(0.04, 0.03), 0.02);
  EXPECT_EQ(clearance_to_keep(0.015, 0.03), 0.01);
  EXPECT_EQ(clearance_to_keep(0.005, 0.03), 0.005);  // closer already: not closer still
}

// A memory of the points (x, y) (m, odometry frame), each with zero sensitivity.
PointMemory memory_of(std::initializer_list<std::pair<double, double>> points, bool sens) {
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, sens);
  m.begin();
  for (const auto& p : points) m.add_new(p.first, p.second, OdomPose{}, PoseSensitivity{});
  m.commit();
  return m;
}

TEST(Clearance, TakesThePointsWithinReachOutsideTheFootprintIntoTheChairFrame) {
  Clearance c(ChairModel{}, 1.5, 0.03, 0);
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.now(), std::numeric_limits<double>::infinity());
  // Ahead at 0.3 m from the front edge, inside the footprint, and beyond reach.
  const PointMemory m = memory_of({{0.85, 0}, {0.2, 0.1}, {1.6, 0}}, false);
  c.gather(m, OdomPose{}, PoseSensitivity{});
  EXPECT_EQ(c.points(), 1);
  EXPECT_NEAR(c.now(), 0.3, 1e-6);
  // The chair turned by 90 degrees to the left: the point is on its right now, 0.5 m from
  // its right side.
  OdomPose turned;
  turned.theta = std::acos(-1.0) / 2;
  c.gather(m, turned, PoseSensitivity{});
  EXPECT_EQ(c.points(), 1);
  EXPECT_NEAR(c.now(), 0.85 - 0.35, 1e-6);
  c.clear();
  EXPECT_TRUE(c.empty());
}

TEST(Clearance, AlongAPathIsTheLeastDistanceOnTheWayAndAFloorStopsEarly) {
  GuardSpec spec;
  spec.horizon = 0.1;
  PredictedPath path(ChairModel{}, GuardContext{}, spec);
  Clearance c(ChairModel{}, 1.5, 0.03, 0);
  c.gather(memory_of({{1.05, 0}}, false), OdomPose{}, PoseSensitivity{});  // 0.5 m ahead
  const int still = path.predict(0, 0, 0, 0);
  EXPECT_NEAR(c.along(path, still, -1), 0.5, 1e-6);
  const int n = path.predict(0.5, 0, 0.5, 0);
  const double d = c.along(path, n, -1);
  EXPECT_NEAR(d, 0.5 - path.x(n - 1), 1e-6);  // the closest is where it stops
  EXPECT_GE(c.along(path, n, 0.1), 0.1);  // never below the floor: some value above it
  EXPECT_LT(c.along(path, n, 0.45), 0.45);  // below it: stops there, below the floor too
  EXPECT_EQ(c.along(path, 0, -1), std::numeric_limits<double>::infinity());
}

TEST(Clearance, AnOdometryToleranceKeepsThePointsRegionClear) {
  // A point 0.65 m ahead of the front edge, its sensitivity zero, while the pose's is 5 m per
  // unit forward error (it drove 5 m since): with a 12 % tolerance the point stands for a
  // segment 0.6 m either way, whose near end is 5 cm ahead of the front edge.
  GuardSpec spec;
  spec.horizon = 0.1;
  PredictedPath path(ChairModel{}, GuardContext{}, spec);
  const int n = path.predict(0.5, 0, 0.5, 0);
  const PointMemory m = memory_of({{1.2, 0}}, true);
  PoseSensitivity moved;
  moved.v_x = 5.0;
  Clearance sure(ChairModel{}, 1.5, 0.03, 0.12);
  sure.gather(m, OdomPose{}, PoseSensitivity{});  // no uncertainty: the point itself
  EXPECT_TRUE(sure.uncertain_passes(path, n, 0.03));
  Clearance unsure(ChairModel{}, 1.5, 0.03, 0.12);
  unsure.gather(m, OdomPose{}, moved);
  EXPECT_FALSE(unsure.uncertain_passes(path, n, 0.03));
  const int still = path.predict(0, 0, 0, 0);
  EXPECT_TRUE(unsure.uncertain_passes(path, still, 0.03));  // standing still keeps it
}

}  // namespace
