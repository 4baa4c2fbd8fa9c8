#include "cdds/deploy/point_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "guard_scan.hpp"

using namespace cdds::deploy;
using cdds::deploy::guard_test::scan_of;
using cdds::deploy::guard_test::Segment;

namespace {

// The memory after one scan of `world` from the pose (x, 0, 0), the chair there too.
void see(PointMemory& m, const std::vector<Segment>& world, double x) {
  ScanReturns r(ChairModel{}, GuardContext{});
  const std::vector<float> ranges = scan_of(world, x, 0, 0);
  r.read(ranges.data());
  OdomPose p;
  p.x = x;
  m.update(r, ranges.data(), p, p, PoseSensitivity{});
}

TEST(PointMemory, KeepsOnePointPerCentimetreCellTheFirstAddedSinceBegin) {
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, false);
  m.begin();
  EXPECT_TRUE(m.add(1.001, 0.001));
  EXPECT_FALSE(m.add(1.009, 0.009));       // the same cell
  EXPECT_TRUE(m.add(1.011, 0.001));        // the next one
  EXPECT_TRUE(m.add(1.005, 0.005, true));  // `always`: kept, and the cell not claimed
  EXPECT_TRUE(m.add(-1.005, -0.005));      // negative coordinates are cells of their own
  EXPECT_EQ(m.size(), 0u);                 // nothing is current before commit()
  m.commit();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m.x(0), 1.001);
  m.begin();  // a new memory: every cell free again
  EXPECT_TRUE(m.add(1.009, 0.009));
  m.commit();
  EXPECT_EQ(m.size(), 1u);
  m.clear();
  EXPECT_EQ(m.size(), 0u);
}

TEST(PointMemory, HoldsAtMostItsCapacity) {
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, false);
  m.begin();
  size_t kept = 0;
  for (size_t i = 0; i < PointMemory::kMaxPoints + 10; ++i)
    kept += m.add(0.02 * static_cast<double>(i % 1000), 0.02 * static_cast<double>(i / 1000));
  m.commit();
  EXPECT_EQ(kept, PointMemory::kMaxPoints);
  EXPECT_EQ(m.size(), PointMemory::kMaxPoints);
}

TEST(PointMemory, AScanOfAWallIsFilledInEveryCentimetreOnTheWall) {
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, false);
  see(m, {{1.55, -0.5, 1.55, 0.5}}, 0);  // 1 m ahead of the LiDAR, 1 m wide
  EXPECT_GT(m.size(), 70u);  // about one per centimetre: more than the ~55 returns
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_NEAR(m.x(i), 1.55, 1e-4) << i;
    EXPECT_LE(std::abs(m.y(i)), 0.5 + 1e-4) << i;
  }
}

TEST(PointMemory, ForgetsBeyondTheMemoryRadiusAndWhatTheScanSeesThrough) {
  const std::vector<Segment> box = {{1.0, -0.2, 1.0, 0.2}};
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, false);
  see(m, box, 0);
  const size_t box_points = m.size();
  ASSERT_GT(box_points, 0u);
  see(m, {}, 0);  // no return sees through nothing
  EXPECT_EQ(m.size(), box_points);
  see(m, {{3.0, -9, 3.0, 9}}, 0);  // a return from beyond the box: gone; the far wall kept
  for (size_t i = 0; i < m.size(); ++i) EXPECT_NEAR(m.x(i), 3.0, 1e-4);
  see(m, {}, 0);  // the far wall, 3 m from O, is beyond the 2 m memory
  EXPECT_EQ(m.size(), 0u);
  // Points the chair now stands on are dropped too (range noise, not an obstacle).
  see(m, box, 0);
  see(m, {}, 1.0);  // O on the box's line: inside the footprint
  EXPECT_EQ(m.size(), 0u);
}

TEST(PointMemory, ANewPointTakesThePosesSensitivityAtTheScan) {
  PointMemory m(ChairModel{}, GuardContext{}, 2.0, true);
  PoseSensitivity s;
  s.v_x = 0.5;
  s.v_theta = 0.1;
  s.w_y = 0.2;
  s.w_theta = 0.3;
  OdomPose scan;
  scan.x = 1.0;
  m.begin();
  m.add_new(2.0, 0.5, scan, s);
  m.commit();
  ASSERT_EQ(m.size(), 1u);
  const double* p = m.sensitivity(0);
  EXPECT_DOUBLE_EQ(p[0], 0.5 - 0.1 * 0.5);  // v_x - v_theta * (y - scan.y)
  EXPECT_DOUBLE_EQ(p[1], 0.0 + 0.1 * 1.0);  // v_y + v_theta * (x - scan.x)
  EXPECT_DOUBLE_EQ(p[2], 0.0 - 0.3 * 0.5);
  EXPECT_DOUBLE_EQ(p[3], 0.2 + 0.3 * 1.0);
}

}  // namespace
