// Kinematics (Eqs. 1-2) behind the motor model, collisions, the distance query, random boxes,
// determinism.
#include "cdds/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "cdds/core/error.hpp"

using namespace cdds::sim;

namespace {

const char* kOpen = R"(name: open
arena: {width: 30, height: 30}
start: {pose: [15, 15, 0]}
)";

const char* kBoxes = R"(name: boxes
arena: {width: 10, height: 10}
walls:
  - {from: [5, 0], to: [5, 4]}
random_boxes: {count: [5, 8], size: [0.3, 0.6], angle: [0, 1], clearance_start: 1.0,
               clearance_route: 0.5}
start: {region: [[1, 1], [4, 9]]}
route: [[2, 5], [8, 8]]
)";

std::shared_ptr<const WorldSpec> world(const char* text) {
  return std::make_shared<const WorldSpec>(parse_world(text, "test.yaml"));
}

std::shared_ptr<const LidarSpec> quiet_lidar() {
  LidarSpec l;
  l.noise_sigma = 0;
  return std::make_shared<const LidarSpec>(l);
}

}  // namespace

TEST(MotorModel, LagAndAccelerationLimit) {
  ChairSpec c;
  c.motor_tau = 0.2;
  c.accel_max = 1e9;
  // Pure first-order lag: after one time constant, 1 - 1/e of the step.
  double w = 0;
  for (int k = 0; k < 100; ++k) w = motor_update(c, w, 2.0, 0.002);
  EXPECT_NEAR(w, 2.0 * (1 - std::exp(-1.0)), 1e-9);
  // The acceleration limit caps the change per step.
  c.accel_max = 3.0;
  EXPECT_NEAR(motor_update(c, 0.0, 5.0, 0.1), 0.3, 1e-12);
  // The wheel speed limit.
  c.motor_tau = 0;
  c.accel_max = 1e9;
  EXPECT_DOUBLE_EQ(motor_update(c, 0.0, 100.0, 0.1), c.wheel_speed_max);
}

TEST(Kinematics, SettledSpeedsFollowEqs1And2) {
  auto chair = std::make_shared<const ChairSpec>();
  Simulation sim(world(kOpen), chair, quiet_lidar());
  sim.reset(1);
  const double v_ref = 0.6, omega_ref = 0.4;
  for (int k = 0; k < 30; ++k) sim.step(v_ref, omega_ref);  // 3 s, the motors settle
  const WheelCommands cmd = sim.wheel_commands();
  const double R = chair->wheel_radius, d = chair->d;
  EXPECT_NEAR(cmd.right, (v_ref + omega_ref * d) / R, 1e-12);
  EXPECT_NEAR(cmd.left, (v_ref - omega_ref * d) / R, 1e-12);
  const WheelCommands w = sim.wheel_speeds();
  EXPECT_NEAR(w.left, cmd.left, 1e-6);
  EXPECT_NEAR(w.right, cmd.right, 1e-6);
  EXPECT_NEAR(sim.v(), (w.right + w.left) * R / 2, 1e-5);             // Eq. 2
  EXPECT_NEAR(sim.omega(), (w.right - w.left) * R / (2 * d), 1e-5);   // Eq. 1
  EXPECT_NEAR(sim.v(), v_ref, 1e-5);
  EXPECT_NEAR(sim.omega(), omega_ref, 1e-5);
  EXPECT_NEAR(sim.time(), 3.0, 1e-9);
}

TEST(Kinematics, CommandsAreNotFollowedInstantly) {
  Simulation sim(world(kOpen), std::make_shared<const ChairSpec>(), quiet_lidar());
  sim.reset(1);
  sim.step(1.0, 0.0);
  EXPECT_GT(sim.v(), 0.05);
  EXPECT_LT(sim.v(), 0.9);
  sim.step(-1.0, 5.0);  // clipped to [-v_reverse, v_max] x [-omega_max, omega_max]
  EXPECT_NEAR(sim.wheel_commands().right - sim.wheel_commands().left,
              2 * sim.chair().d * sim.chair().omega_max / sim.chair().wheel_radius, 1e-12);
}

TEST(Kinematics, ReversesAtMostAtVReverse) {
  // The default chair backs up at most at 0.3 m/s; one with v_reverse 0 does not move.
  Simulation sim(world(kOpen), std::make_shared<const ChairSpec>(), quiet_lidar());
  sim.reset(1);
  const double x0 = sim.pose().x, y0 = sim.pose().y, th = sim.pose().theta;
  for (int k = 0; k < 30; ++k) sim.step(-1.0, 0.0);
  EXPECT_NEAR(sim.v(), -0.3, 1e-3);
  const double along = (sim.pose().x - x0) * std::cos(th) + (sim.pose().y - y0) * std::sin(th);
  EXPECT_LT(along, -0.6);  // about 3 s at up to 0.3 m/s, backwards
  EXPECT_GT(along, -0.9);
  auto forward_only = std::make_shared<ChairSpec>();
  forward_only->v_reverse = 0;
  Simulation fixed(world(kOpen), forward_only, quiet_lidar());
  fixed.reset(1);
  for (int k = 0; k < 10; ++k) fixed.step(-1.0, 0.0);
  EXPECT_EQ(fixed.v(), 0.0);
  EXPECT_EQ(fixed.pose().x, x0);
}

TEST(Kinematics, StraightLineAndCircle) {
  ChairSpec c;
  c.motor_tau = 0;
  c.accel_max = 1e6;
  auto chair = std::make_shared<const ChairSpec>(c);
  Simulation sim(world(kOpen), chair, quiet_lidar());
  sim.reset(1);
  for (int k = 0; k < 50; ++k) sim.step(0.8, 0.0);
  EXPECT_NEAR(sim.pose().x, 15 + 0.8 * 5.0, 1e-3);
  EXPECT_NEAR(sim.pose().y, 15, 1e-4);
  // A full turn at V = 0.5, Omega = 0.5: radius 1 m, back near the start after 2 pi / 0.5 s.
  sim.reset(1);
  const int n = static_cast<int>(std::round(2 * M_PI / 0.5 / c.control_period));
  double max_r_err = 0;
  for (int k = 0; k < n; ++k) {
    sim.step(0.5, 0.5);
    const double r = std::hypot(sim.pose().x - 15, sim.pose().y - 16);
    max_r_err = std::max(max_r_err, std::abs(r - 1.0));
  }
  EXPECT_LT(max_r_err, 0.01);  // explicit sub-steps of 25 ms on a 1 m circle
  EXPECT_NEAR(std::remainder(sim.pose().theta, 2 * M_PI), 0.5 * n * 0.1 - 2 * M_PI, 1e-3);
}

TEST(Collision, DrivingIntoAWallIsDetected) {
  Simulation sim(world(kOpen), std::make_shared<const ChairSpec>(), quiet_lidar());
  sim.reset(3, {28.0, 15.0, 0.0});  // front at x = 28.55, the wall at x = 30
  EXPECT_NEAR(sim.nearest_obstacle_distance(), 30 - 28.55, 1e-4);
  int steps = 0;
  while (!sim.collided() && steps < 100) {
    EXPECT_GT(sim.nearest_obstacle_distance(), 0.0);
    sim.step(1.0, 0.0);
    ++steps;
  }
  EXPECT_TRUE(sim.collided());
  EXPECT_LE(sim.nearest_obstacle_distance(), 1e-3);
  EXPECT_GT(steps, 10);
}

TEST(Collision, StartInsideAWallIsAnInputError) {
  const char* text = R"(name: blocked
arena: {width: 4, height: 4}
walls: [{from: [0, 1.5], to: [4, 1.5]}]
start: {pose: [1, 1.2, 0]}
)";
  try {
    Simulation sim(world(text), std::make_shared<const ChairSpec>(), quiet_lidar());
    FAIL() << "no error";
  } catch (const cdds::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.yaml:4: start: the chair's footprint at the start pose overlaps a wall or box");
  }
}

TEST(RandomBoxes, RePlacedEachResetWithClearance) {
  auto w = world(kBoxes);
  Simulation sim(w, std::make_shared<const ChairSpec>(), quiet_lidar());
  sim.reset(11);
  const auto first = sim.random_boxes();
  ASSERT_GE(first.size(), 5u);
  EXPECT_GT(sim.nearest_obstacle_distance(), 0.0);
  for (uint64_t seed = 12; seed < 40; ++seed) {
    sim.reset(seed);
    EXPECT_GE(sim.random_boxes().size(), 5u);
    EXPECT_LE(sim.random_boxes().size(), 8u);
    const Pose p = sim.pose();
    EXPECT_GE(p.x, 1.0);
    EXPECT_LE(p.x, 4.0);
    for (const auto& b : sim.random_boxes()) {
      // Clearance from the start footprint: the box centre is at least 1 m + its half-size away
      // from the footprint boundary, hence more than 1 m from O.
      EXPECT_GT(std::hypot(b.center.x - p.x, b.center.y - p.y), 1.0);
      EXPECT_FALSE(w->point_in_obstacle(b.center));
    }
    EXPECT_EQ(sim.obstacle_polygons().size(), w->obstacles.size() + sim.random_boxes().size());
  }
  sim.reset(11);
  ASSERT_EQ(sim.random_boxes().size(), first.size());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(sim.random_boxes()[i].center.x, first[i].center.x);
}

TEST(RandomDoors, EachResetDrawsTheWidthAndTheWallFollows) {
  // The chair (0.7 m wide) stands in the gap of a door across its path, centred: its clearance
  // is half of what the gap leaves beside it.
  const char* text = R"(name: door
arena: {width: 10, height: 6}
doors:
  - {from: [5, 0], to: [5, 6], at: [5, 3], width: [0.8, 1.2]}
start: {pose: [5, 3, 0]}
)";
  const auto w = world(text);
  Simulation sim(w, std::make_shared<const ChairSpec>(), quiet_lidar());
  // Before any reset the door is at its narrowest.
  ASSERT_EQ(sim.door_widths().size(), 1u);
  EXPECT_DOUBLE_EQ(sim.door_widths()[0], 0.8);
  EXPECT_NEAR(sim.footprint_clearance({5, 3, 0}), (0.8 - 0.7) / 2, 1e-6);
  double lo = 9, hi = 0;
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    sim.reset(seed);
    const double width = sim.door_widths()[0];
    ASSERT_GE(width, 0.8);
    ASSERT_LE(width, 1.2);
    ASSERT_NEAR(sim.nearest_obstacle_distance(), (width - 0.7) / 2, 1e-5) << "seed " << seed;
    EXPECT_EQ(sim.obstacle_polygons().size(), w->obstacles.size() + 2);
    lo = std::min(lo, width);
    hi = std::max(hi, width);
  }
  EXPECT_LT(lo, 0.82);
  EXPECT_GT(hi, 1.18);
  // The same seed draws the same width.
  sim.reset(7);
  const double first = sim.door_widths()[0];
  sim.reset(8);
  sim.reset(7);
  EXPECT_EQ(sim.door_widths()[0], first);
  // The LiDAR sees the drawn wall: facing it, 5 cm beside the gap's edge the beam straight ahead
  // hits the wall (face at x = 4.95, the sensor at 3.5 + 0.55); 5 cm inside it, it passes.
  const int ahead = static_cast<int>(sim.scan().size()) / 2;
  for (uint64_t seed : {3, 4}) {
    sim.reset(seed);
    const double edge = 3.0 + sim.door_widths()[0] / 2;
    sim.reset(seed, Pose{3.5, edge + 0.05, 0.0});
    EXPECT_NEAR(sim.scan()[ahead], 0.9, 0.01) << "seed " << seed;
    sim.reset(seed, Pose{3.5, edge - 0.05, 0.0});
    EXPECT_GT(sim.scan()[ahead], 5.0) << "seed " << seed;
  }
}

TEST(Determinism, SameSeedSameCommandsSameTrajectory) {
  auto w = world(kBoxes);
  LidarSpec l;
  l.noise_sigma = 0.02;
  auto lidar = std::make_shared<const LidarSpec>(l);
  auto chair = std::make_shared<const ChairSpec>();
  Simulation a(w, chair, lidar), b(w, chair, lidar);
  a.reset(5);
  b.reset(99);
  b.reset(5);  // a previous episode must leave no trace
  for (int k = 0; k < 80; ++k) {
    const double v = 0.5 + 0.5 * std::sin(k * 0.3), om = std::cos(k * 0.17);
    a.step(v, om);
    b.step(v, om);
    ASSERT_EQ(a.pose().x, b.pose().x);
    ASSERT_EQ(a.pose().y, b.pose().y);
    ASSERT_EQ(a.pose().theta, b.pose().theta);
    ASSERT_EQ(a.scan(), b.scan());
    ASSERT_EQ(a.collided(), b.collided());
  }
}

TEST(Mirror, TheMirroredWorldDrivesAsTheMirrorImage) {
  const char* text = R"(name: asym
arena: {width: 8, height: 6}
walls:
  - {from: [0, 2], to: [3, 2]}
  - {center: [6, 4.5], size: [1.0, 0.4], angle: 0.3}
boxes:
  - {center: [4.5, 2.5], size: [0.5, 0.4], angle: 0.7}
doors:
  - {from: [5, 0], to: [5, 6], at: [5, 1.2], width: 0.9}
start: {pose: [2, 1, 0.4]}
)";
  const auto chair = std::make_shared<const ChairSpec>();
  const auto world_a = std::make_shared<const WorldSpec>(parse_world(text, "a.yaml"));
  const auto world_b = std::make_shared<const WorldSpec>(parse_world(text, "b.yaml", {"mirror=true"}));
  Simulation a(world_a, chair, quiet_lidar()), b(world_b, chair, quiet_lidar());
  a.reset(1);
  b.reset(1);
  const int beams = static_cast<int>(a.scan().size());
  int far = 0, compared = 0;
  for (int k = 0; k < 60; ++k) {
    const double v = 0.5, omega = 0.6 * std::sin(0.1 * k);
    a.step(v, omega);
    b.step(v, -omega);  // the mirror image of a left turn is a right turn
    const Pose pa = a.pose(), pb = b.pose();
    ASSERT_NEAR(pb.x, 8 - pa.x, 1e-3) << "step " << k;
    ASSERT_NEAR(pb.y, pa.y, 1e-3) << "step " << k;
    ASSERT_NEAR(std::remainder(pb.theta - (M_PI - pa.theta), 2 * M_PI), 0, 1e-3) << "step " << k;
    ASSERT_EQ(a.collided(), b.collided()) << "step " << k;
    // Beam i looks right of the heading as much as beam beams-1-i looks left.
    for (int i = 0; i < beams; ++i, ++compared)
      if (std::abs(a.scan()[i] - b.scan()[beams - 1 - i]) > 1e-2) ++far;
  }
  EXPECT_LE(far, compared / 200) << "beams whose range differs from the mirrored beam's";
  EXPECT_LT(a.nearest_obstacle_distance(), 10.0);
}
