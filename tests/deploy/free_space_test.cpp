#include "cdds/deploy/free_space.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cdds::deploy;

namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(FreeSpace, KnowsNothingUntilMarkedAndNothingAfterClear) {
  FreeSpace none;  // no cells at all
  none.mark_segment(0, 0, 1, 0);
  EXPECT_FALSE(none.known_free(0.5, 0));

  FreeSpace f(0.04, 64);
  EXPECT_FALSE(f.known_free(0, 0));
  f.mark_rectangle(0, 0, 1, 0, 0.5, 0.3);
  EXPECT_TRUE(f.known_free(0, 0));
  f.clear();
  EXPECT_FALSE(f.known_free(0, 0));
}

TEST(FreeSpace, ASegmentIsKnownFreeAlongItsMiddleOnly) {
  // One segment marks one line of cells: a point on it has unmarked cells beside it. Three
  // parallel ones a cell apart make the middle one's points known free, not the ends'.
  FreeSpace f(0.04, 64);
  f.mark_segment(0.02, 0.02, 1.02, 0.02);
  EXPECT_FALSE(f.known_free(0.5, 0.02));
  for (const double y : {-0.02, 0.06}) f.mark_segment(0.02, y, 1.02, y);
  EXPECT_TRUE(f.known_free(0.5, 0.02));
  EXPECT_TRUE(f.known_free(0.98, 0.02));   // the last cell but one
  EXPECT_FALSE(f.known_free(1.02, 0.02));  // the end's cell: nothing marked beyond it
  EXPECT_FALSE(f.known_free(0.5, 0.07));   // beside the outer segments
}

TEST(FreeSpace, SegmentsMarkEveryCellTheyCrossInAnyDirection) {
  // Fans of rays from one point, every direction, fill the disc they cover: a point well
  // inside is known free whatever the quadrant, a point beyond the rays' reach is not.
  FreeSpace f(0.04, 128);
  const double ox = 0.013, oy = -0.007, reach = 1.0;
  for (int k = 0; k < 720; ++k) {
    const double a = 2 * kPi * k / 720;
    f.mark_segment(ox, oy, ox + reach * std::cos(a), oy + reach * std::sin(a));
  }
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * kPi * (k + 0.3) / 16;
    EXPECT_TRUE(f.known_free(ox + 0.8 * std::cos(a), oy + 0.8 * std::sin(a))) << k;
    EXPECT_FALSE(f.known_free(ox + 1.15 * std::cos(a), oy + 1.15 * std::sin(a))) << k;
  }
  // Axis-parallel and single-cell segments.
  FreeSpace g(0.04, 64);
  g.mark_segment(0.1, 0.1, 0.1, 0.1);
  for (const double x : {0.06, 0.1, 0.14}) g.mark_segment(x, -0.5, x, 0.5);
  EXPECT_TRUE(g.known_free(0.1, 0.0));
  EXPECT_FALSE(g.known_free(0.1, 0.52));
}

TEST(FreeSpace, NoPointInsideAnObstacleIsKnownFree) {
  // Rays from a LiDAR at the origin in every direction of the half plane ahead, each to the
  // first hit of a 0.3 x 0.3 m box at (1.0..1.3, -0.15..0.15) or to 2 m: the space before
  // the box and beside it is known free, the box's inside and its shadow are not.
  FreeSpace f(0.04, 128);
  const double x0 = 1.0, x1 = 1.3, y0 = -0.15, y1 = 0.15;
  for (int k = 0; k <= 1800; ++k) {
    const double a = -kPi / 2 + kPi * k / 1800;
    const double dx = std::cos(a), dy = std::sin(a);
    double r = 2.0;
    if (dx > 0) {
      const double t = x0 / dx;  // the near face, x = x0
      if (std::abs(t * dy) <= y1) r = std::min(r, t);
    }
    f.mark_segment(0, 0, r * dx, r * dy);
  }
  EXPECT_TRUE(f.known_free(0.7, 0.0));
  EXPECT_TRUE(f.known_free(1.15, 0.35));  // beside the box
  for (double x = x0 + 0.005; x < x1; x += 0.01) {
    for (double y = y0 + 0.005; y < y1; y += 0.01) {
      ASSERT_FALSE(f.known_free(x, y)) << x << " " << y;
    }
  }
  EXPECT_FALSE(f.known_free(1.6, 0.0));  // in its shadow
}

TEST(FreeSpace, ARectangleMarksTheCellsWhoseCentresItCovers) {
  // A footprint turned by 30 degrees: points well inside it are known free, points a few
  // centimetres outside its edge are not.
  FreeSpace f(0.04, 128);
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  f.mark_rectangle(0.3, -0.2, c, s, 0.55, 0.35);
  auto at = [&](double u, double v) {  // a point in the rectangle's frame
    return f.known_free(0.3 + c * u - s * v, -0.2 + s * u + c * v);
  };
  EXPECT_TRUE(at(0, 0));
  EXPECT_TRUE(at(0.45, 0.25));
  EXPECT_TRUE(at(-0.45, -0.25));
  EXPECT_FALSE(at(0.6, 0));
  EXPECT_FALSE(at(0, -0.4));
}

TEST(FreeSpace, TheWindowWrapsAndForgetsRatherThanMistakes) {
  // 16 cells of 0.1 m: a cell 1.6 m away shares a slot. Marking there forgets the cell here
  // (unknown again), and the cell here never reads as free because of the one there.
  FreeSpace f(0.1, 16);
  f.mark_rectangle(0, 0, 1, 0, 0.3, 0.3);
  EXPECT_TRUE(f.known_free(0, 0));
  EXPECT_FALSE(f.known_free(1.6, 0));  // the same slots, another cell
  f.mark_rectangle(1.6, 0, 1, 0, 0.3, 0.3);
  EXPECT_TRUE(f.known_free(1.6, 0));
  EXPECT_FALSE(f.known_free(0, 0));
  // Negative coordinates wrap the same way.
  f.mark_rectangle(-1.6, -3.2, 1, 0, 0.3, 0.3);
  EXPECT_TRUE(f.known_free(-1.6, -3.2));
  EXPECT_FALSE(f.known_free(1.6, 0));
}

}  // namespace
