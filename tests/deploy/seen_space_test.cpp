#include "cdds/deploy/seen_space.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "guard_scan.hpp"

using namespace cdds::deploy;
using cdds::deploy::guard_test::scan_of;
using cdds::deploy::guard_test::Segment;

namespace {

TEST(SeenSpace, KnowsWhereTheFootprintHasBeenFree) {
  SeenSpace seen(ChairModel{});
  EXPECT_FALSE(seen.known_free(OdomPose{}, 0, 0));
  seen.mark_footprint(OdomPose{}, 0.0);
  EXPECT_TRUE(seen.known_free(OdomPose{}, 0, 0));
  EXPECT_FALSE(seen.known_free(OdomPose{}, 0.9, 0));  // 35 cm ahead of the front edge
  seen.mark_footprint(OdomPose{}, 0.6);               // a run's start: 0.6 m around it too
  EXPECT_TRUE(seen.known_free(OdomPose{}, 0.9, 0));
  seen.clear();
  EXPECT_FALSE(seen.known_free(OdomPose{}, 0, 0));
  SeenSpace none;  // default: nothing is ever known free
  none.mark_footprint(OdomPose{}, 0.0);
  EXPECT_FALSE(none.known_free(OdomPose{}, 0, 0));
}

TEST(SeenSpace, KnowsFreeWhereBeamsWentThroughToTheirReturnsWithinTwoMetres) {
  // A wall 1.5 m ahead of the LiDAR: in front of it is seen; behind it, and beyond 2 m of a
  // beam without the wall, is not. A beam without a return marks nothing.
  ScanReturns r(ChairModel{}, GuardContext{});
  r.read(scan_of({{2.05, -0.6, 2.05, 0.6}}, 0, 0, 0).data());
  SeenSpace seen(ChairModel{});
  seen.mark_rays(r, OdomPose{});
  EXPECT_TRUE(seen.known_free(OdomPose{}, 1.5, 0));
  EXPECT_FALSE(seen.known_free(OdomPose{}, 2.3, 0));  // behind the wall
  EXPECT_FALSE(seen.known_free(OdomPose{}, 1.0, 1.0));  // toward no return
  // In another chair frame: the chair 1 m ahead sees the same cell 1 m nearer.
  OdomPose ahead;
  ahead.x = 1.0;
  EXPECT_TRUE(seen.known_free(ahead, 0.5, 0));
}

TEST(SeenSpace, APathKeepsTheEdgeInKnownFreeSpaceBehindTheLimitOnly) {
  GuardSpec spec;
  spec.horizon = 0.5;
  PredictedPath path(ChairModel{}, GuardContext{}, spec);
  SeenSpace seen(ChairModel{});
  seen.mark_footprint(OdomPose{}, 0.0);  // only where it stands
  // Turning on the spot swings the corners out into space never seen.
  const int turn = path.predict(0, 1.0, 0, 0);
  EXPECT_FALSE(seen.path_known_free(OdomPose{}, path, turn, 0.55));
  // Straight ahead only the front edge moves out, beyond the limit (the LiDAR's view).
  const int ahead = path.predict(0.5, 0, 0, 0);
  EXPECT_TRUE(seen.path_known_free(OdomPose{}, path, ahead, 0.55));
  // Reversing takes the rear edge out, and a back-up checks the whole edge.
  const int back = path.predict(-0.2, 0, 0, 0);
  EXPECT_FALSE(seen.path_known_free(OdomPose{}, path, back, 1e9));
  // With the space around it known, the turn passes.
  seen.mark_footprint(OdomPose{}, 0.6);
  const int again = path.predict(0, 1.0, 0, 0);
  EXPECT_TRUE(seen.path_known_free(OdomPose{}, path, again, 0.55));
}

}  // namespace
