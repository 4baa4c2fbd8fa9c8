#include "cdds/deploy/scan_returns.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "guard_scan.hpp"

using namespace cdds::deploy;
using cdds::deploy::guard_test::scan_of;
using cdds::deploy::guard_test::Segment;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The bearing (rad, from the LiDAR's axis) of beam i of GuardContext{}'s 360 over 180 degrees.
double bearing(int i) { return -kPi / 2 + (i + 0.5) * kPi / 360; }

TEST(ScanReturns, GroupsTwoBeamsPerDegreeAndKeepsEachGroupsNearestReturn) {
  ScanReturns s(ChairModel{}, GuardContext{});
  EXPECT_EQ(s.stride(), 2);
  EXPECT_EQ(s.groups(), 180);
  std::vector<float> ranges(360, 6.0f);  // range_max: no return anywhere
  s.read(ranges.data());
  for (int g = 0; g < s.groups(); ++g) EXPECT_FALSE(s.returned(g)) << g;
  ranges[10] = 2.0f;
  ranges[11] = 1.0f;
  s.read(ranges.data());
  ASSERT_TRUE(s.returned(5));
  EXPECT_EQ(s.range(5), 1.0);
  EXPECT_DOUBLE_EQ(s.x(5), 0.55 + std::cos(bearing(11)));
  EXPECT_DOUBLE_EQ(s.y(5), std::sin(bearing(11)));
  EXPECT_DOUBLE_EQ(s.beam_cos(5), std::cos(bearing(11)));
  EXPECT_FALSE(s.returned(4));
}

TEST(ScanReturns, NoReturnAndNoDataGiveNoPoint) {
  ScanReturns s(ChairModel{}, GuardContext{});
  std::vector<float> ranges(360, std::numeric_limits<float>::quiet_NaN());
  ranges[0] = std::numeric_limits<float>::infinity();
  ranges[1] = 7.0f;  // beyond range_max
  s.read(ranges.data());
  for (int g = 0; g < s.groups(); ++g) EXPECT_FALSE(s.returned(g)) << g;
}

TEST(ScanReturns, AReturnClippedToTheMinimumRangeIsOneMillimetreOffTheFootprint) {
  // Straight ahead the LiDAR sits on the front edge: 1 mm out along the beam (marched in
  // half-millimetre steps).
  std::vector<float> ranges(360, 6.0f);
  ranges[180] = 0.05f;
  ScanReturns s(ChairModel{}, GuardContext{});
  s.read(ranges.data());
  ASSERT_TRUE(s.returned(90));
  EXPECT_GE(s.range(90), 0.001 - 1e-12);
  EXPECT_LE(s.range(90), 0.0015 + 1e-12);
  const Footprint f{ChairModel{}};
  const double off = std::sqrt(f.outside2(s.x(90), s.y(90)));
  EXPECT_GE(off, 0.001 - 1e-5);
  EXPECT_LE(off, 0.0015 + 1e-5);
  // A scan from a pose 10 cm behind where the chair is now: the return is at the window now.
  const double x_scan = s.x(90);
  OdomPose now;
  now.x = 0.1;
  s.place_near(now, OdomPose{});
  EXPECT_NEAR(s.x(90), 0.1 + x_scan, 1e-12);
  EXPECT_NEAR(s.y(90), 0.0, 1e-5);
  // From the same pose nothing moves.
  s.read(ranges.data());
  s.place_near(OdomPose{}, OdomPose{});
  EXPECT_EQ(s.x(90), x_scan);
}

TEST(ScanReturns, JoinsNeighbouringReturnsOfOneSurfaceButNotAcrossADoor) {
  // A wall 1 m ahead of the LiDAR with a 0.8 m door in it, centred ahead.
  const std::vector<Segment> wall = {{1.55, -3, 1.55, -0.4}, {1.55, 0.4, 1.55, 3}};
  ScanReturns s(ChairModel{}, GuardContext{});
  s.read(scan_of(wall, 0, 0, 0).data());
  int joined = 0, across = 0;
  for (int g = 0; g + 1 < s.groups(); ++g) {
    if (!s.joined(g)) continue;
    ++joined;
    if (s.y(g) * s.y(g + 1) < 0) ++across;  // one on each side of the door
  }
  EXPECT_GT(joined, 40);
  EXPECT_EQ(across, 0);
  EXPECT_FALSE(s.returned(90));  // through the door: no return
}

TEST(ScanReturns, FindsAConvexCornerBetweenTwoBeamsButNotOnAFlatWall) {
  // A blunt corner (faces turning by 23 degrees) pointing at the LiDAR, 0.95 m ahead of it:
  // beams 179 and 180 (groups 89 and 90) straddle it.
  const std::vector<Segment> box = {{1.5, 0.002, 1.7, 1.002}, {1.5, 0.002, 1.7, -0.998}};
  ScanReturns s(ChairModel{}, GuardContext{});
  s.read(scan_of(box, 0, 0, 0).data());
  double cx = 0, cy = 0;
  ASSERT_TRUE(s.corner(89, &cx, &cy));
  EXPECT_NEAR(cx, 1.5, 1e-4);
  EXPECT_NEAR(cy, 0.002, 1e-4);
  EXPECT_GT(s.x(89), 1.5);  // the returns beside it lie behind the tip
  s.read(scan_of({{1.5, -3, 1.5, 3}}, 0, 0, 0).data());
  for (int g = 0; g < s.groups(); ++g) EXPECT_FALSE(s.corner(g, &cx, &cy)) << g;
}

}  // namespace
