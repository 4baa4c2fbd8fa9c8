#include "cdds/control/policy_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cdds/control/make_controller.hpp"
#include "cdds/core/error.hpp"
#include "scan_geometry.hpp"

namespace cdds::control {
namespace {

// A one-layer tanh actor made by hand (21 bins + 4 speeds -> 2):
//   a1 = tanh(2 * obs[10] - 1)  (the centre bin: slower when something is ahead)
//   a2 = tanh(obs[22])          (obs[22] = omega_user / omega_max)
deploy::ActorModel hand_made_actor() {
  deploy::PolicyMeta meta;  // 360 beams over pi, 21 bins, 6 m, 1 m/s, 1 rad/s
  deploy::ActorModel m = deploy::make_zero_actor({25, 2}, {"tanh"}, meta);
  m.W[0](0, 10) = 2.0f;
  m.b[0](0) = -1.0f;
  m.W[0](1, 22) = 1.0f;
  return m;
}

ControlInput input(const std::vector<float>& scan, double v_user, double omega_user) {
  ControlInput in;
  in.scan = &scan;
  in.lidar = LidarGeometry{};
  in.v_user = v_user;
  in.omega_user = omega_user;
  return in;
}

TEST(PolicyController, RunsTheActorOnTheScanAndTheUserCommand) {
  PolicyController c(deploy::Policy(hand_made_actor()), "hand-made");
  EXPECT_EQ(c.name(), "cdds");
  const LidarGeometry lidar;
  const std::vector<float> free = testing::free_scan(lidar);
  ControlOutput out = c.act(input(free, 0.5, 0.3));
  // Eq. 4: v = v_max (a1 + 1) / 2 with a1 = tanh(2 * 6/6 - 1); omega = omega_max * tanh(0.3).
  EXPECT_NEAR(out.v_ref, (std::tanh(1.0) + 1) / 2, 1e-6);
  EXPECT_NEAR(out.omega_ref, std::tanh(0.3), 1e-6);

  std::vector<float> wall = free;
  // The centre bin reads 1.5 m (its nearest beams are 0.25 deg off-axis: 1.5 / cos(0.25 deg)).
  testing::add_segment(wall, lidar, 1.5, -3.0, 1.5, 3.0);
  out = c.act(input(wall, 0.5, 0.3));
  EXPECT_NEAR(out.v_ref, (std::tanh(2 * 1.5 / 6 - 1) + 1) / 2, 1e-5);
  EXPECT_LT(out.v_ref, 0.3);
}

TEST(PolicyController, ClipsToItsOwnSpeedLimits) {
  PolicyController c(deploy::Policy(hand_made_actor()), "hand-made", SpeedLimits{0.5, 0.1});
  const std::vector<float> free = testing::free_scan(LidarGeometry{});
  const ControlOutput out = c.act(input(free, 0.5, 1.0));
  EXPECT_DOUBLE_EQ(out.v_ref, 0.5);
  EXPECT_DOUBLE_EQ(out.omega_ref, 0.1);
}

TEST(PolicyController, LetsItsGuardsBackUpThroughTheSpeedLimits) {
  // After 1.5 m in the open, a wall 5 mm ahead and the user pushing on: the guard holds the
  // chair 0.3 s, then backs up at 0.25 m/s, below the default limits' 0 m/s of reverse.
  // Without a back-up: held.
  const LidarGeometry lidar;
  const std::vector<float> free = testing::free_scan(lidar);
  std::vector<float> wall = free;
  testing::add_segment(wall, lidar, 0.005, -3.0, 0.005, 3.0);
  for (const double after : {0.3, 0.0}) {
    deploy::ActorModel m = hand_made_actor();
    m.meta.guard = {0.1, 0.03, 2.0, after, 0.3, 0.25};
    PolicyController c(deploy::Policy(m), "guarded");
    for (int k = 0; k < 30; ++k) {
      ControlInput in = input(free, 0.5, 0.0);
      in.v_chair = 0.5;
      c.act(in);
    }
    std::vector<double> v;
    for (int k = 0; k < 4; ++k) v.push_back(c.act(input(wall, 0.5, 0.0)).v_ref);
    EXPECT_EQ(v[0], 0.0);
    EXPECT_EQ(v[2], 0.0);
    EXPECT_EQ(v[3], after > 0 ? -0.25 : 0.0) << after;
  }
}

TEST(PolicyController, GivesAKnownScanAgeToItsGuard) {
  // A wall coming nearer at 0.5 m/s while the chair turns, the user pushing on. A scan one
  // period old by its stamp (in.scan_age, as cdds eval gives it under lidar.latency and
  // cdds_assist_node from the header) makes the guard place it as a file with
  // guard.scan_latency 1 does; an age of 0 as a file with latency 0 does; the two differ.
  const LidarGeometry lidar;
  auto drive = [&](int file_latency, double scan_age) {
    deploy::ActorModel m = hand_made_actor();
    m.meta.guard = {0.1, 0.03, 2.0, 0.3, 0.3, 0.25};
    m.meta.guard.scan_latency = file_latency;
    PolicyController c(deploy::Policy(m), "guarded");
    std::vector<double> out;
    for (int k = 0; k < 30; ++k) {
      std::vector<float> scan = testing::free_scan(lidar);
      const double d = 1.2 - 0.05 * k;
      testing::add_segment(scan, lidar, d, -3.0, d + 0.3, 3.0);
      ControlInput in = input(scan, 0.5, 0.2);
      in.v_chair = 0.5;
      in.omega_chair = 0.2;
      in.scan_age = scan_age;
      const ControlOutput o = c.act(in);
      out.push_back(o.v_ref);
      out.push_back(o.omega_ref);
    }
    return out;
  };
  EXPECT_EQ(drive(0, 0.1), drive(1, -1));
  EXPECT_EQ(drive(1, 0.0), drive(0, -1));
  EXPECT_NE(drive(0, 0.1), drive(0, 0.0));
}

TEST(PolicyController, AScanFromAnotherLidarIsAnInputError) {
  PolicyController c(deploy::Policy(hand_made_actor()), "actor.h5");
  LidarGeometry other;
  other.beams = 180;
  const std::vector<float> scan = testing::free_scan(other);
  ControlInput in = input(scan, 0.5, 0.0);
  in.lidar = other;
  EXPECT_THROW(c.act(in), InputError);
  LidarGeometry wide;
  wide.fov = 1.5 * testing::kPi;
  const std::vector<float> scan2 = testing::free_scan(wide);
  in = input(scan2, 0.5, 0.0);
  in.lidar = wide;
  try {
    c.act(in);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actor.h5"), std::string::npos) << e.what();
  }
}

TEST(MakeController, BuildsEachControllerByName) {
  ControllerOptions opt;
  EXPECT_EQ(make_controller("brs", opt)->name(), "brs");
  EXPECT_EQ(make_controller("vfh", opt)->name(), "vfh");
  opt.policy_model = std::make_shared<const deploy::ActorModel>(hand_made_actor());
  EXPECT_EQ(make_controller("cdds", opt)->name(), "cdds");
  EXPECT_EQ(controller_names(), (std::vector<std::string>{"brs", "vfh", "cdds"}));
}

TEST(MakeController, LoadsAPolicyFile) {
  const std::string path = ::testing::TempDir() + "control_test_actor.h5";
  deploy::save_actor(path, hand_made_actor());
  ControllerOptions opt;
  opt.policy_path = path;
  std::unique_ptr<Controller> c = make_controller("cdds", opt);
  const std::vector<float> free = testing::free_scan(LidarGeometry{});
  EXPECT_NEAR(c->act(input(free, 0.5, 0.3)).omega_ref, std::tanh(0.3), 1e-6);
  std::remove(path.c_str());
}

TEST(MakeController, BadRequestsAreInputErrors) {
  EXPECT_THROW(make_controller("dwa"), InputError);
  try {
    make_controller("vhf");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("brs, vfh, cdds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_controller("cdds"), InputError) << "no policy given";
  ControllerOptions opt;
  opt.policy_path = ::testing::TempDir() + "no_such_actor.h5";
  EXPECT_THROW(make_controller("cdds", opt), InputError);
  opt = ControllerOptions{};
  opt.vfh.num_sectors = 0;
  EXPECT_THROW(make_controller("vfh", opt), InputError);
}

}  // namespace
}  // namespace cdds::control
