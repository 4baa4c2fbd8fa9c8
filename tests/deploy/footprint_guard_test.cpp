#include "cdds/deploy/footprint_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "guard_scan.hpp"

using namespace cdds::deploy;
using cdds::deploy::guard_test::scan_of;
using cdds::deploy::guard_test::Segment;

namespace {

constexpr double kPi = 3.14159265358979323846;

FootprintGuard make_guard(double horizon = 0.3, double margin = 0.05, double memory = 2.0) {
  GuardSpec spec;
  spec.horizon = horizon;
  spec.margin = margin;
  spec.memory = memory;
  return FootprintGuard(spec, ChairModel{}, GuardContext{});
}

// A wall across the way, `gap` m ahead of the footprint's front edge (x = 0.55).
std::vector<Segment> wall_ahead(double gap) { return {{0.55 + gap, -3, 0.55 + gap, 3}}; }

// `world` with walls 1.5 m to both sides of the x axis, from x = -5 to 5: a room whose walls
// return every beam a seen_only guard needs to know the space beside the chair free (a beam
// without a return marks nothing).
std::vector<Segment> with_sides(std::vector<Segment> world) {
  world.push_back({-5, 1.5, 5, 1.5});
  world.push_back({-5, -1.5, 5, -1.5});
  return world;
}

// A wall to the left of the chair's way along +x, 5 cm from its left side, from x = 0.9 to 1.5:
// ahead when the chair starts at the origin, beside it once it has driven 1.2 m.
const std::vector<Segment> kSideWall = {{0.9, 0.40, 1.5, 0.40}};

// Drives the guard's chair along +x at `v` for `steps` control periods (the world's scans, the
// speeds measured as v).
void drive(FootprintGuard& g, const std::vector<Segment>& world, double v, int steps) {
  for (int k = 0; k < steps; ++k) {
    const double x = v * 0.1 * k;
    g.observe(scan_of(world, x, 0, 0).data(), v, 0);
  }
}

TEST(FootprintGuard, OffByDefaultAndWithoutPointsLeavesTheCommand) {
  FootprintGuard off;
  EXPECT_FALSE(off.enabled());
  double v = 1, w = 1;
  EXPECT_FALSE(off.apply(&v, &w));
  EXPECT_EQ(v, 1);
  EXPECT_EQ(w, 1);

  FootprintGuard g = make_guard();
  const std::vector<float> empty(360, 6.0f);  // no returns at all
  g.observe(empty.data(), 0, 0);
  EXPECT_EQ(g.points(), 0);
  EXPECT_FALSE(g.apply(&v, &w));
  EXPECT_EQ(v, 1);
}

TEST(FootprintGuard, FarWallsLeaveTheCommand) {
  FootprintGuard g = make_guard();
  g.observe(scan_of(wall_ahead(1.5), 0, 0, 0).data(), 0.5, 0);
  EXPECT_EQ(g.points(), 0);  // beyond reach: 2.05 m from O (reach 1.46 m)
  g.observe(scan_of(wall_ahead(0.5), 0, 0, 0).data(), 0.5, 0);
  EXPECT_GT(g.points(), 0);
  double v = 0.5, w = 0.3;
  EXPECT_FALSE(g.apply(&v, &w));  // stops in time from 0.5 m/s, 0.5 m ahead
  EXPECT_EQ(v, 0.5);
  EXPECT_EQ(w, 0.3);
}

TEST(FootprintGuard, SlowsDownBeforeAWallAheadAndTheResultKeepsTheMargin) {
  FootprintGuard g = make_guard();
  g.observe(scan_of(wall_ahead(0.25), 0, 0, 0).data(), 0.5, 0);
  EXPECT_NEAR(g.clearance_now(), 0.25, 0.01);
  EXPECT_LT(g.predicted_clearance(1.0, 0), 0.05);  // full speed would hit it
  double v = 1.0, w = 0.0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_LT(v, 1.0);
  EXPECT_GE(g.predicted_clearance(v, w), 0.05);
  // Already moving at 0.5 m/s, it cannot stop within 5 cm of a wall 6 cm ahead whatever it
  // asks: it stops.
  g.observe(scan_of(wall_ahead(0.06), 0, 0, 0).data(), 0.5, 0);
  v = 0.8;
  w = 0.5;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(w, 0.0);
}

TEST(FootprintGuard, RemembersAWallThatHasLeftTheLidarsView) {
  FootprintGuard g = make_guard();
  FootprintGuard blind = make_guard(0.3, 0.05, 0.0);  // the current scan only
  drive(g, kSideWall, 0.5, 25);
  drive(blind, kSideWall, 0.5, 25);
  // 24 control periods at 0.5 m/s: 1.2 m along x, by odometry.
  EXPECT_NEAR(g.odom_x(), 1.2, 1e-6);
  EXPECT_NEAR(g.odom_y(), 0.0, 1e-9);
  // The wall is now beside the chair's left side (x in [-0.3, 0.3]), behind the LiDAR.
  EXPECT_NEAR(g.clearance_now(), 0.05, 0.01);
  EXPECT_EQ(blind.points(), 0);
  // Turning left swings the side into it: the guard turns less; the blind one cannot know.
  double v = 0.5, w = 1.0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_LT(w, 1.0);
  EXPECT_GE(g.predicted_clearance(v, w), 0.025);
  double bv = 0.5, bw = 1.0;
  EXPECT_FALSE(blind.apply(&bv, &bw));
  // Turning right swings the rear half of the side into it; driving straight on passes.
  v = 0.5;
  w = -0.5;
  EXPECT_TRUE(g.apply(&v, &w));
  v = 0.5;
  w = 0.0;
  EXPECT_FALSE(g.apply(&v, &w));
}

TEST(FootprintGuard, StandingStillForgetsNothingAndClearForgetsEverything) {
  FootprintGuard g = make_guard();
  drive(g, kSideWall, 0.5, 25);
  const int points = g.points();
  for (int k = 0; k < 600; ++k) {  // a minute at rest, the wall still out of view
    g.observe(scan_of(kSideWall, 1.2, 0, 0).data(), 0, 0);
  }
  EXPECT_EQ(g.points(), points);
  double v = 0.0, w = 1.0;
  EXPECT_TRUE(g.apply(&v, &w));
  g.clear();
  EXPECT_EQ(g.points(), 0);
  EXPECT_EQ(g.odom_x(), 0.0);
}

TEST(FootprintGuard, ForgetsWhatIsFartherThanTheMemoryRadius) {
  FootprintGuard g = make_guard();  // memory 2 m
  drive(g, kSideWall, 0.5, 25);
  EXPECT_GT(g.remembered(), 0);
  // Driving on to x = 4.3: the wall (x <= 1.5) is 2.8 m or more behind O.
  for (int k = 25; k < 87; ++k) g.observe(scan_of(kSideWall, 0.05 * k, 0, 0).data(), 0.5, 0);
  EXPECT_NEAR(g.odom_x(), 4.3, 1e-6);
  EXPECT_EQ(g.remembered(), 0);
}

TEST(FootprintGuard, ForgetsWhatTheLidarSeesThrough) {
  // A box 0.15 m ahead, then gone (someone walked away): the next scan sees through its place
  // to a wall 3 m ahead.
  const std::vector<Segment> box = {{0.70, -0.2, 0.70, 0.2}};
  const std::vector<Segment> back = {{3.0, -9, 3.0, 9}};
  FootprintGuard g = make_guard();
  g.observe(scan_of(box, 0, 0, 0).data(), 0, 0);
  EXPECT_GT(g.remembered(), 0);
  const int box_points = g.remembered();
  double v = 1.0, w = 0.0;
  EXPECT_TRUE(g.apply(&v, &w));
  // No return is not seeing through (glass, black, a dropout read so), nor is no data (NaN):
  // the box is kept, and the command still held.
  g.observe(scan_of({}, 0, 0, 0).data(), 0, 0);
  EXPECT_EQ(g.remembered(), box_points);
  std::vector<float> unread(360, std::numeric_limits<float>::quiet_NaN());
  g.observe(unread.data(), 0, 0);
  std::vector<float> inf(360, std::numeric_limits<float>::infinity());
  g.observe(inf.data(), 0, 0);
  EXPECT_EQ(g.remembered(), box_points);
  v = 1.0;
  EXPECT_TRUE(g.apply(&v, &w));
  // A return from beyond it sees through it: the command passes.
  g.observe(scan_of(back, 0, 0, 0).data(), 0, 0);
  v = 1.0;
  EXPECT_FALSE(g.apply(&v, &w));
  g.observe(scan_of({}, 0, 0, 0).data(), 0, 0);
  EXPECT_EQ(g.remembered(), 0);  // and the wall, 3 m ahead of O, is beyond the 2 m memory
  // A point behind another obstacle (the beam stops short of it) is kept.
  const std::vector<Segment> far = {{1.25, -0.1, 1.25, 0.1}};
  g.observe(scan_of(far, 0, 0, 0).data(), 0, 0);
  const int seen = g.remembered();
  g.observe(scan_of({{0.85, -0.5, 0.85, 0.5}, far[0]}, 0, 0, 0).data(), 0, 0);
  EXPECT_GT(g.remembered(), seen);  // the far points and the new near ones
}

TEST(FootprintGuard, IgnoresRememberedPointsInsideTheFootprint) {
  // One scan with a noise-like return 5 cm ahead of the front-right corner (a real obstacle
  // there would be hit), then, one period at 1 m/s later, a wall 0.35 m ahead of the front
  // edge.
  const std::vector<Segment> ghost = {{0.60, -0.345, 0.60, -0.335}};
  FootprintGuard g = make_guard(0.1, 0.03);
  g.observe(scan_of(ghost, 0, 0, 0).data(), 1.0, 0);
  double v = 1.0, w = 0;
  g.apply(&v, &w);
  g.observe(scan_of(wall_ahead(0.45), 0.1, 0, 0).data(), 1.0, 0);
  // The remembered return is now inside the footprint (and out of the LiDAR's view), which
  // cannot be: the clearance is the wall's.
  EXPECT_NEAR(g.odom_x(), 0.1, 1e-9);
  EXPECT_NEAR(g.clearance_now(), 0.35, 0.01);
  // So the guard still keeps its margin to the wall (with the point kept, the clearance now
  // would be 0 and any command would pass).
  EXPECT_LT(g.predicted_clearance(1.0, 0), 0.03);
  v = 1.0;
  w = 0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_LT(v, 1.0);
}

TEST(FootprintGuard, FillsInASurfaceBetweenNeighbouringReturnsButNotADoor) {
  // A wall along the chair's left, seen at a glancing angle: its returns, one per degree, are
  // up to 6 cm apart; filled in, the wall is there every centimetre.
  const std::vector<Segment> side = {{0.6, 0.45, 1.6, 0.45}};
  FootprintGuard g = make_guard(0.1, 0.03);
  g.observe(scan_of(side, 0, 0, 0).data(), 0, 0);
  int returns = 0;
  for (int a = 0; a < 180; ++a) {  // the 1-degree groups whose beams hit the wall
    const double bearing = (a + 0.5 - 90) * kPi / 180;
    if (bearing > 0 && std::atan2(0.45, 1.6 - 0.55) < bearing &&
        bearing < std::atan2(0.45, 0.6 - 0.55))
      ++returns;
  }
  EXPECT_GT(g.remembered(), returns + 20) << returns;  // the joins' points, a cell apart
  // A 0.81 m door 0.5 m ahead stays open: straight through keeps 5 cm a side.
  const std::vector<Segment> door = {{1.05, -3, 1.05, -0.405}, {1.05, 0.405, 1.05, 3}};
  FootprintGuard d = make_guard(0.1, 0.03);
  d.observe(scan_of(door, 0, 0, 0).data(), 0.3, 0);
  EXPECT_GT(d.predicted_clearance(0.3, 0), 0.04);
}

TEST(FootprintGuard, TakesAReturnClippedToTheMinimumRangeAsTouching) {
  // A wall 2 cm ahead of the LiDAR on the front edge; the LiDAR cannot measure below 5 cm and
  // reports 5 cm on every beam that hits it that close.
  std::vector<float> ranges = scan_of(wall_ahead(0.02), 0, 0, 0);
  for (float& r : ranges) r = std::max(r, 0.05f);
  FootprintGuard g = make_guard(0.1, 0.03);
  g.observe(ranges.data(), 0, 0);
  // Taken at 5 cm, the wall would leave room to creep on; the guard keeps it 1 mm off instead.
  EXPECT_LT(g.clearance_now(), 0.002);
  double v = 0.05, w = 0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_EQ(v, 0.0);
}

// The simulator's wheels (sim::motor_update) and sub-steps, in the test's own words: the chair
// of ChairModel{} driven by a command for one control period of 4 sub-steps, each moving the
// pose straight along the heading at its start while the heading turns.
struct TrueChair {
  double x = 0, y = 0, theta = 0, left = 0, right = 0;  // pose, wheel speeds (rad/s)
  void step(double v, double omega) {
    const ChairModel c;
    const double dt = 0.1 / c.motor_steps;
    const double ref_l = (v - omega * c.half_track) / c.wheel_radius;
    const double ref_r = (v + omega * c.half_track) / c.wheel_radius;
    for (int k = 0; k < c.motor_steps; ++k) {
      auto update = [&](double w, double ref) {
        const double change = std::clamp((ref - w) * (1 - std::exp(-dt / c.motor_tau)),
                                         -c.wheel_accel_max * dt, c.wheel_accel_max * dt);
        return std::clamp(w + change, -c.wheel_speed_max, c.wheel_speed_max);
      };
      left = update(left, ref_l);
      right = update(right, ref_r);
      x += (left + right) * c.wheel_radius / 2 * dt * std::cos(theta);
      y += (left + right) * c.wheel_radius / 2 * dt * std::sin(theta);
      theta += (right - left) * c.wheel_radius / (2 * c.half_track) * dt;
    }
  }
  double v() const { return (left + right) * ChairModel{}.wheel_radius / 2; }
  double omega() const {
    return (right - left) * ChairModel{}.wheel_radius / (2 * ChairModel{}.half_track);
  }
};

TEST(FootprintGuard, OdometryFollowsTheMotorModelBetweenMeasurements) {
  // Starts, turns both ways and stops, with a new command every period: the mean of two
  // measured speeds is off by millimetres here (the lag and the sub-steps); the guard's
  // odometry replays the motors toward the command it let through.
  FootprintGuard g = make_guard(0.1, 0.03);
  const std::vector<float> empty(360, 6.0f);
  TrueChair chair;
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    g.observe(empty.data(), chair.v(), chair.omega());
    worst = std::max({worst, std::abs(g.odom_x() - chair.x), std::abs(g.odom_y() - chair.y),
                      std::abs(g.odom_theta() - chair.theta)});
    double v = k < 80 ? 0.6 * (k % 20 < 10 ? 1.0 : 0.3) : 0.0;
    double w = k < 80 ? std::sin(0.4 * k) : 0.0;
    g.apply(&v, &w);  // no points: unchanged, and remembered as sent
    chair.step(v, w);
  }
  EXPECT_GT(std::hypot(chair.x, chair.y), 2.0);  // it went somewhere
  EXPECT_LT(worst, 1e-6);
}

TEST(FootprintGuard, OdometryFollowsAnArc) {
  FootprintGuard g = make_guard();
  const std::vector<float> empty(360, 6.0f);
  // 0.5 m/s and 0.5 rad/s for 2 pi seconds: a full circle of radius 1 m.
  const int steps = static_cast<int>(std::lround(2 * kPi / 0.1));
  for (int k = 0; k <= steps; ++k) g.observe(empty.data(), 0.5, 0.5);
  EXPECT_NEAR(g.odom_theta(), steps * 0.05, 1e-9);
  EXPECT_NEAR(std::hypot(g.odom_x() - std::sin(g.odom_theta()),
                         g.odom_y() - (1 - std::cos(g.odom_theta()))),
              0.0, 1e-6);
}

// The deployment's guard (0.1 s, 3 cm) with a back-up after `after` s.
// With `seen_only`, no space is taken as free at the start (start_free 0).
FootprintGuard backing_guard(double after, double distance = 0.3, double speed = 0.3,
                             bool seen_only = false) {
  GuardSpec spec;
  spec.seen_only = seen_only;
  spec.start_free = 0;
  spec.horizon = 0.1;
  spec.margin = 0.03;
  spec.backup_after = after;
  spec.backup_distance = distance;
  spec.backup_speed = speed;
  return FootprintGuard(spec, ChairModel{}, GuardContext{});
}

// Closed loop: the chair (TrueChair, from rest at the origin facing +x) in `world`, the guard
// given (v_cmd, omega_cmd) and the user's (v_cmd, omega_user) every period; returns the
// commands it sent.
std::vector<std::pair<double, double>> loop(FootprintGuard& g, const std::vector<Segment>& world,
                                            TrueChair& chair, double v_cmd, double omega_cmd,
                                            double omega_user, int steps) {
  std::vector<std::pair<double, double>> sent;
  for (int k = 0; k < steps; ++k) {
    g.observe(scan_of(world, chair.x, chair.y, chair.theta).data(), chair.v(), chair.omega());
    double v = v_cmd, w = omega_cmd;
    g.apply(&v, &w, v_cmd, omega_user);
    sent.emplace_back(v, w);
    chair.step(v, w);
  }
  return sent;
}

// The commands sent, from the first back-up step on: how many back-up steps in a row and the
// turn rates they had.
struct BackUp {
  int before = -1;  // commands sent before it (-1: none came)
  int steps = 0;
  std::vector<double> omegas;
};
BackUp first_back_up(const std::vector<std::pair<double, double>>& sent) {
  BackUp b;
  for (size_t k = 0; k < sent.size(); ++k) {
    if (sent[k].first < 0) {
      if (b.before < 0) b.before = static_cast<int>(k);
      ++b.steps;
      b.omegas.push_back(sent[k].second);
    } else if (b.before >= 0) {
      break;
    }
  }
  return b;
}

TEST(FootprintGuard, BacksUpOutOfATrapTurningAsTheUserSteers) {
  // Driving at a wall 2 m ahead: the guard stops the chair short of it, where no forward
  // command nor turn on the spot keeps the clearance.
  const std::vector<Segment> world = wall_ahead(2.0);
  FootprintGuard g = backing_guard(0.3);
  TrueChair chair;
  const auto sent = loop(g, world, chair, 0.5, 0.0, 0.4, 60);
  const BackUp b = first_back_up(sent);
  ASSERT_GE(b.before, 3);
  for (int k = b.before - 3; k < b.before; ++k) EXPECT_EQ(sent[k].first, 0.0);  // 0.3 s held
  // Then 0.3 m at 0.3 m/s: 10 periods backing up, turning at the user's 0.4 rad/s, and the
  // command again, guarded as before: the wall is far enough now to drive on.
  EXPECT_EQ(b.steps, 10);
  for (double w : b.omegas) EXPECT_EQ(w, 0.4);
  ASSERT_LT(b.before + b.steps, 60);
  EXPECT_GT(sent[static_cast<size_t>(b.before + b.steps)].first, 0.0);
}

TEST(FootprintGuard, BacksUpNoFartherThanItHasCome) {
  // From 0.5 m, less than the chair's length: it has not seen what is beside and behind it, and
  // holds. From 1.35 m, it stops a few centimetres short of the wall and backs up the ~0.22 m
  // beyond its length that it has seen: 7 periods at 0.3 m/s, not the 10 of 0.3 m. With
  // seen_only (and nothing taken as free at the start) one period less: the 7th period's
  // prediction, braking included, would take the rear edge to within a free-space cell of where
  // it started, and nothing behind that is known free.
  for (const bool seen_only : {false, true}) {
    for (const auto& [gap, steps] : {std::pair<double, int>{0.5, 0}, {1.35, seen_only ? 6 : 7}}) {
      FootprintGuard g = backing_guard(0.3, 0.3, 0.3, seen_only);
      TrueChair chair;
      const BackUp b =
          first_back_up(loop(g, with_sides(wall_ahead(gap)), chair, 0.5, 0.0, 0.0, 60));
      EXPECT_EQ(b.steps, steps) << gap << " " << seen_only;
    }
  }
  // A back-up under way ends as soon as the user stops asking to go forward.
  FootprintGuard probe = backing_guard(0.3);
  TrueChair other;
  const BackUp b = first_back_up(loop(probe, wall_ahead(2.0), other, 0.5, 0.0, 0.0, 60));
  ASSERT_GE(b.before, 0);
  FootprintGuard let_go = backing_guard(0.3);
  TrueChair third;
  loop(let_go, wall_ahead(2.0), third, 0.5, 0.0, 0.0, b.before + 1);
  EXPECT_TRUE(let_go.backing_up());
  for (const auto& c : loop(let_go, wall_ahead(2.0), third, 0.0, 0.0, 0.0, 5))
    EXPECT_GE(c.first, 0.0);
  EXPECT_FALSE(let_go.backing_up());
}

TEST(FootprintGuard, BacksUpOnlyAsFarAsAWallRememberedBehindAllows) {
  // The chair drives 1.5 m at a wall A (x = 2.2), turns on the spot to face away from it, and
  // finds a wall B 5 mm ahead: A is now 12.5 cm behind its rear edge, out of the LiDAR's view,
  // known from the way in. The back-up stops short of A instead of going the full 0.3 m.
  const std::vector<Segment> a = {{2.2, -3, 2.2, 3}};
  FootprintGuard g = backing_guard(0.3);
  drive(g, a, 0.5, 31);  // to x = 1.5 by odometry, measured 0.5 m/s
  // Before a first command the odometry integrates the mean of two measured speeds: the true
  // pose here follows the same rule, so that the scans are taken where the guard thinks.
  double x = 1.5, theta = 0, v_prev = 0.5, w_prev = 0;
  const double omega = kPi / 3.0;  // half a turn: half a step, 29 steps, half a step of 0.1 s
  std::vector<std::pair<double, double>> measured = {{0, 0}};
  for (int k = 0; k < 30; ++k) measured.emplace_back(0, -omega);
  measured.emplace_back(0, 0);
  for (const auto& [v, w] : measured) {
    x += (v_prev + v) / 2 * 0.1 * std::cos(theta);
    theta += (w_prev + w) / 2 * 0.1;
    v_prev = v;
    w_prev = w;
    g.observe(scan_of(a, x, 0, theta).data(), v, w);
  }
  ASSERT_NEAR(std::remainder(theta - kPi, 2 * kPi), 0.0, 1e-9);
  ASSERT_NEAR(g.odom_x(), x, 1e-9);
  const std::vector<Segment> world = {a[0], {x - 0.555, -3, x - 0.555, 3}};  // B appears
  TrueChair chair;
  chair.x = x;
  chair.theta = theta;
  int backing = 0;
  double rear_gap = 1.0;
  for (int k = 0; k < 30; ++k) {
    if (loop(g, world, chair, 0.5, 0.0, 0.0, 1)[0].first < 0) ++backing;
    rear_gap = std::min(rear_gap, 2.2 - (chair.x - 0.55 * std::cos(chair.theta)));
  }
  EXPECT_GT(backing, 0);
  EXPECT_LT(backing, 10);
  EXPECT_GT(rear_gap, 0.009);  // never within the 1 cm floor of A
}

TEST(FootprintGuard, HoldsTheChairWithoutABackUp) {
  FootprintGuard off = backing_guard(0.0);  // backup_after 0: never
  TrueChair chair;
  for (const auto& c : loop(off, wall_ahead(2.0), chair, 0.5, 0.0, 0.4, 60))
    EXPECT_GE(c.first, 0.0);
}

TEST(FootprintGuard, BacksUpStraightWhenTheUsersTurnWouldSwingTheRearIntoAWall) {
  // A wall along the chair's left, 2 cm off its side, seen ahead while it drove 2 m along it,
  // and one across the way: backing up while turning right swings the rear-left corner into
  // the side wall, so the guard turns less or backs up straight, and never within 1 cm of it.
  const std::vector<Segment> world = {{-1.0, 0.37, 5.0, 0.37}, {2.55, -3, 2.55, 3}};
  FootprintGuard g = backing_guard(0.3);
  TrueChair chair;
  std::vector<std::pair<double, double>> sent;
  double side = 1.0;
  for (int k = 0; k < 60; ++k) {
    sent.push_back(loop(g, world, chair, 0.5, 0.0, -1.0, 1)[0]);
    const double c = std::cos(chair.theta), s = std::sin(chair.theta);
    for (const double sx : {-0.55, 0.55})  // the left corners' distance to y = 0.37
      side = std::min(side, 0.37 - (chair.y + s * sx + c * 0.35));
  }
  const BackUp b = first_back_up(sent);
  ASSERT_GT(b.steps, 0);
  EXPECT_LT(*std::max_element(b.omegas.begin(), b.omegas.end()), 0.0 + 1e-12);
  EXPECT_GT(*std::min_element(b.omegas.begin(), b.omegas.end()), -1.0);  // never the user's
  EXPECT_GT(side, 0.01);
}

// The default config's guard (one control period's horizon, a 3 cm margin), with seen_only as
// given and start_free m around the footprint taken as free at the start.
FootprintGuard seen_guard(bool seen_only, double start_free) {
  GuardSpec spec;
  spec.horizon = 0.1;
  spec.margin = 0.03;
  spec.seen_only = seen_only;
  spec.start_free = start_free;
  return FootprintGuard(spec, ChairModel{}, GuardContext{});
}

}  // namespace

TEST(FootprintGuard, SeenOnlyTurnsTheFootprintOnlyWhereItHasBeenOrHasSeen) {
  // A wall 1 m ahead, so that there is a point within reach. At the start, a turn on the spot
  // swings the rear corners beside and behind the footprint, where the LiDAR has not looked:
  // with seen_only and nothing taken as free there the guard turns no faster than keeps them
  // within 1 mm of where they are; with start_free
  // 0.6 m, or without seen_only, the turn passes. After driving its length and more between
  // walls 1.5 m to the sides, the same turn passes: beside the chair was ahead of the LiDAR on
  // the way, and the beams returned from the walls. Without the walls (no returns) it is not.
  const std::vector<Segment> world = wall_ahead(1.0 - 0.55);
  auto turn_at_start = [&](bool seen_only, double start_free) {
    FootprintGuard g = seen_guard(seen_only, start_free);
    g.observe(scan_of(world, 0, 0, 0).data(), 0, 0);
    double v = 0, w = 1.0;
    g.apply(&v, &w);
    return std::make_pair(v, w);
  };
  const auto held = turn_at_start(true, 0.0);  // a slow turn at most: within 1 mm of the footprint
  EXPECT_EQ(held.first, 0.0);
  EXPECT_LE(held.second, 0.2 + 1e-12);
  EXPECT_EQ(turn_at_start(true, 0.6), std::make_pair(0.0, 1.0));
  EXPECT_EQ(turn_at_start(false, 0.0), std::make_pair(0.0, 1.0));
  EXPECT_FALSE(FootprintGuard(GuardSpec{}, ChairModel{}, GuardContext{}).known_free(0, 0));

  FootprintGuard open = seen_guard(true, 0.0);
  drive(open, wall_ahead(3.2), 0.5, 31);
  EXPECT_FALSE(open.known_free(-0.6, 0.4));  // no return from beside: not known free

  FootprintGuard g = seen_guard(true, 0.0);
  const std::vector<Segment> far = with_sides(wall_ahead(3.2));  // 1 m ahead of O after 1.5 m
  drive(g, far, 0.5, 31);
  EXPECT_TRUE(g.known_free(-0.6, 0.4));   // beside and behind the rear: driven past
  EXPECT_FALSE(g.known_free(0, 3.0));     // far to the side: beyond the walls
  g.observe(scan_of(far, 1.5, 0, 0).data(), 0, 0);
  double v = 0, w = 1.0;
  EXPECT_FALSE(g.apply(&v, &w));
  EXPECT_EQ(w, 1.0);
}

TEST(FootprintGuard, SeenOnlyDoesNotCreepIntoUnseenSpaceByTurnsTooSmallToCount) {
  // Nothing beside or behind the footprint is known free (start_free 0), and the user asks
  // for a slow turn on the spot, step after step. Where the footprint stands becomes known free
  // at every observe, so a tolerance around it lets the rear creep outward by that much every
  // step: with 1 cm it had turned 0.19 rad after 40 steps, into a box face 1 mm beside the rear
  // that no beam had seen (worlds/stress/box_field, docs/training.md "Fourteenth pass").
  const std::vector<Segment> world = wall_ahead(1.0 - 0.55);
  FootprintGuard g = seen_guard(true, 0.0);
  double w_measured = 0;
  for (int k = 0; k < 40; ++k) {
    g.observe(scan_of(world, g.odom_x(), g.odom_y(), g.odom_theta()).data(), 0, w_measured);
    double v = 0, w = 0.05;
    g.apply(&v, &w);
    w_measured = w;
  }
  EXPECT_LT(std::abs(g.odom_theta()), 0.005);
  // A straight command still passes: the sides slide along themselves.
  double v = 0.3, w = 0;
  EXPECT_FALSE(g.apply(&v, &w));
}

TEST(FootprintGuard, ACornerBetweenTwoBeamsIsNoFartherThanItIs) {
  // A square box turned 45 degrees, its corner pointing back at the LiDAR, 0.5 m ahead of the
  // footprint's front: the beams return from its two faces, and the corner's tip falls between
  // two of the stored points (one per degree, 9 mm apart there). The chord between them cuts
  // the corner by up to 4 mm (docs/training.md, fourteenth pass); the guard's clearance must
  // never exceed the true one, wherever the tip falls between the beams.
  const double gap = 0.5, half = 0.3;
  double chord_worst = 0;
  for (int k = 0; k < 20; ++k) {
    const double tip_x = 0.55 + gap, tip_y = 0.0005 * k;  // across one degree
    const std::vector<Segment> box = {{tip_x, tip_y, tip_x + half, tip_y + half},
                                      {tip_x, tip_y, tip_x + half, tip_y - half}};
    FootprintGuard g = make_guard();
    g.observe(scan_of(box, 0, 0, 0).data(), 0, 0);
    EXPECT_LE(g.clearance_now(), gap + 1e-4) << "tip at y = " << tip_y;
    EXPECT_GE(g.clearance_now(), gap - 1e-3) << "tip at y = " << tip_y;
    // What the chord alone would say: the nearest point of the scan's returns.
    const std::vector<float> r = scan_of(box, 0, 0, 0);
    double nearest = 1e9;
    for (int i = 0; i < 360; ++i)
      if (r[static_cast<size_t>(i)] < 6) {
        const double a = -kPi / 2 + (i + 0.5) * kPi / 360;
        nearest = std::min(nearest, 0.55 + r[static_cast<size_t>(i)] * std::cos(a) - 0.55);
      }
    chord_worst = std::max(chord_worst, nearest - gap);
  }
  EXPECT_GT(chord_worst, 1e-3);  // the test can fail: returns alone miss the tip by > 1 mm
  // A flat wall gets no corner: its clearance is the wall's.
  FootprintGuard flat = make_guard();
  flat.observe(scan_of(wall_ahead(0.2), 0, 0, 0).data(), 0, 0);
  EXPECT_NEAR(flat.clearance_now(), 0.2, 2e-3);
}

TEST(FootprintGuard, PlacesALateScanWhereTheChairWasWhenItWasTaken) {
  // Driving at 0.5 m/s toward a wall: scans one period late put the wall 5 cm farther than it
  // is unless the guard knows the latency and places them at the pose of one period before.
  const std::vector<Segment> world = wall_ahead(1.0);
  GuardSpec spec;
  spec.horizon = 0.1;
  FootprintGuard fresh(spec, ChairModel{}, GuardContext{});
  FootprintGuard naive(spec, ChairModel{}, GuardContext{});
  spec.scan_latency = 1;
  FootprintGuard known(spec, ChairModel{}, GuardContext{});
  std::vector<float> previous = scan_of(world, -0.05, 0, 0);  // already driving
  for (int k = 0; k < 10; ++k) {
    const double x = 0.05 * k;
    const std::vector<float> now = scan_of(world, x, 0, 0);
    fresh.observe(now.data(), 0.5, 0);
    naive.observe(previous.data(), 0.5, 0);
    known.observe(previous.data(), 0.5, 0);
    previous = now;
  }
  // At x = 0.45 the wall is 0.55 m from the front.
  EXPECT_NEAR(fresh.clearance_now(), 0.55, 2e-3);
  EXPECT_NEAR(known.clearance_now(), 0.55, 2e-3);
  EXPECT_NEAR(naive.clearance_now(), 0.60, 2e-3);
}

TEST(FootprintGuard, PlacesAScanOfAKnownAgeBetweenTwoPoses) {
  // As above, with the age given per scan (a ROS node reads it from the stamps): one period is
  // the file's scan_latency of 1, half a period lies between, and a negative age goes back to
  // the file's setting (0 here).
  const std::vector<Segment> world = wall_ahead(1.0);
  GuardSpec spec;
  spec.horizon = 0.1;
  FootprintGuard one(spec, ChairModel{}, GuardContext{});
  FootprintGuard half(spec, ChairModel{}, GuardContext{});
  FootprintGuard reverted(spec, ChairModel{}, GuardContext{});
  spec.scan_latency = 1;
  FootprintGuard file(spec, ChairModel{}, GuardContext{});
  one.set_scan_age(0.1);
  half.set_scan_age(0.05);
  reverted.set_scan_age(0.1);
  reverted.set_scan_age(-1);
  std::vector<float> previous = scan_of(world, -0.05, 0, 0);  // one period old
  std::vector<float> mid = scan_of(world, -0.025, 0, 0);      // half a period old
  for (int k = 0; k < 10; ++k) {
    const double x = 0.05 * k;
    one.observe(previous.data(), 0.5, 0);
    file.observe(previous.data(), 0.5, 0);
    half.observe(mid.data(), 0.5, 0);
    reverted.observe(previous.data(), 0.5, 0);
    previous = scan_of(world, x, 0, 0);
    mid = scan_of(world, x + 0.025, 0, 0);
    ASSERT_EQ(one.clearance_now(), file.clearance_now()) << k;
  }
  EXPECT_NEAR(one.clearance_now(), 0.55, 2e-3);
  EXPECT_NEAR(half.clearance_now(), 0.55, 2e-3);
  EXPECT_NEAR(reverted.clearance_now(), 0.60, 2e-3);  // placed at the current pose
}

TEST(FootprintGuard, TakesAReturnClippedToTheMinimumRangeInALateScanAsTouchingNow) {
  // A scan a period old with one beam at range_min (dust on the window, or something touching
  // it), the chair driving at 0.5 m/s through open space. Placed where the chair was, the
  // return would lie inside the footprint now, and its clearance of 0 would let any command
  // pass; it is held 1 mm off the footprint as it stands, and the guard stops the chair.
  GuardSpec spec;
  spec.horizon = 0.1;
  spec.margin = 0.03;
  spec.scan_latency = 1;
  FootprintGuard g(spec, ChairModel{}, GuardContext{});
  const std::vector<float> open = scan_of({}, 0, 0, 0);
  for (int k = 0; k < 5; ++k) g.observe(open.data(), 0.5, 0);
  std::vector<float> dust = open;
  dust[dust.size() / 2] = static_cast<float>(GuardContext{}.range_min);
  g.observe(dust.data(), 0.5, 0);
  EXPECT_GT(g.clearance_now(), 0.0);
  EXPECT_LT(g.clearance_now(), 0.002);
  double v = 0.5, w = 0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_EQ(v, 0.0);
}

namespace {

// The true clearance (m) of the default footprint at (x, y, theta) from a segment: the least
// distance of the segment's points (sampled every mm) outside the footprint.
double true_clearance(const Segment& s, double x, double y, double theta) {
  const ChairModel c;
  const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
  const int n = std::max(1, static_cast<int>(len / 0.001));
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double px = s.x0 + (s.x1 - s.x0) * i / n - x, py = s.y0 + (s.y1 - s.y0) * i / n - y;
    const double lx = std::cos(theta) * px + std::sin(theta) * py;
    const double ly = -std::sin(theta) * px + std::cos(theta) * py;
    const double ex = std::max(std::abs(lx) - c.length / 2, 0.0);
    const double ey = std::max(std::abs(ly) - c.width / 2, 0.0);
    best = std::min(best, std::hypot(ex, ey));
  }
  return best;
}

// Drives a true chair past kSideWall and then asks to turn on the spot, through a guard whose
// odometry measures the speeds `scale` times the true ones; the least true clearance (m).
double side_wall_then_turn(double tolerance, double scale, double omega_user) {
  GuardSpec spec;
  spec.horizon = 0.1;
  spec.margin = 0.03;
  spec.odometry_tolerance = tolerance;
  FootprintGuard g(spec, ChairModel{}, GuardContext{});
  TrueChair chair;
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 60; ++k) {
    g.observe(scan_of(kSideWall, chair.x, chair.y, chair.theta).data(), scale * chair.v(),
              scale * chair.omega());
    double v = k < 30 ? 0.4 : 0.0, w = k < 30 ? 0.0 : omega_user;
    g.apply(&v, &w, v, w);
    chair.step(v, w);
    least = std::min(least, true_clearance(kSideWall[0], chair.x, chair.y, chair.theta));
  }
  return least;
}

}  // namespace

TEST(FootprintGuard, OdometryToleranceKeepsAWallTheOdometryMisplacesOff) {
  // The chair drives 1.2 m past a wall 5 cm off its left side, then turns right on the spot,
  // which swings its rear into the wall. With the speeds measured 5 % low the guard places the
  // wall, out of the LiDAR's view by then, too far: the rear comes within 4 mm; 10 % low, it
  // touches. Allowing for the error keeps the chair clear.
  EXPECT_LT(side_wall_then_turn(0.0, 0.95, -0.8), 0.005);
  EXPECT_GT(side_wall_then_turn(0.05, 0.95, -0.8), 0.015);
  EXPECT_EQ(side_wall_then_turn(0.0, 0.90, -0.8), 0.0);
  EXPECT_GT(side_wall_then_turn(0.1, 0.90, -0.8), 0.01);
  // Exact odometry, either way round: never nearer with the tolerance than without.
  for (double w : {-0.8, 0.8})
    EXPECT_GE(side_wall_then_turn(0.05, 1.0, w), side_wall_then_turn(0.0, 1.0, w)) << w;
}

TEST(FootprintGuard, OdometryToleranceLetsTheChairDriveOnPastAWallBeside) {
  // Along the way the chair drove, a scale error moves a remembered point along the wall, not
  // toward the chair: driving straight on beside it is still let through.
  GuardSpec spec;
  spec.horizon = 0.3;
  spec.margin = 0.05;
  spec.odometry_tolerance = 0.05;
  FootprintGuard g(spec, ChairModel{}, GuardContext{});
  drive(g, kSideWall, 0.5, 25);
  EXPECT_NEAR(g.clearance_now(), 0.05, 0.01);
  double v = 0.5, w = 0.0;
  EXPECT_FALSE(g.apply(&v, &w));
  // Turning toward it is refused (or cut) as without the tolerance.
  v = 0.5;
  w = 1.0;
  EXPECT_TRUE(g.apply(&v, &w));
  EXPECT_LT(w, 1.0);
}
