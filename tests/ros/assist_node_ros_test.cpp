// cdds_assist_node over a real ROS master: the matrix of missing, stale, malformed and
// rearranged inputs, bad parameters and the master going away. Each case drives the node one
// control period at a time under a simulated clock (LockstepPlayer) and reads its cmd_vel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include <diagnostic_msgs/DiagnosticArray.h>

#include "cdds/deploy/policy.hpp"
#include "lockstep.hpp"
#include "ros_harness.hpp"

namespace cdds::test {
namespace {

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(ros_env = new RosEnvironment);
const std::string kSource = CDDS_SOURCE_DIR;
const std::string kPolicy = kSource + "/policies/cdds_default.h5";
constexpr float kInf = std::numeric_limits<float>::infinity();

std::unique_ptr<Process> start_node(const std::vector<std::string>& params) {
  static int count = 0;
  const std::string name = "cdds_assist_" + std::to_string(++count);
  std::vector<std::string> argv{CDDS_ASSIST_NODE, "__name:=" + name, "_policy:=" + kPolicy,
                                "_joy_dead_zone:=0"};
  argv.insert(argv.end(), params.begin(), params.end());
  return std::make_unique<Process>(argv, ros_env->path(name + ".log"));
}

// Free space with a wall 4 m ahead; the user pushes forward.
ros::InputStep open_step() {
  ros::InputStep s;
  s.ranges.assign(360, kInf);
  for (int i = 150; i < 210; ++i) s.ranges[i] = 4.0f;
  s.v = 0.4;
  s.v_user = 0.6f;
  return s;
}

struct AssistNodeTest : ::testing::Test {
  ::ros::NodeHandle nh;
  std::unique_ptr<::ros::AsyncSpinner> spinner;
  std::unique_ptr<ros::LockstepPlayer> player;
  std::unique_ptr<Process> node;

  void start(const std::vector<std::string>& params = {}) {
    spinner = std::make_unique<::ros::AsyncSpinner>(1);
    spinner->start();
    player = std::make_unique<ros::LockstepPlayer>(nh);
    node = start_node(params);
    ASSERT_TRUE(player->wait_for_node(20)) << node->output();
    player->start_clock();
  }
  // One period with the given scan (null: none) and odometry/joystick of `s`.
  geometry_msgs::Twist step(const ros::InputStep& s, bool scan = true, bool odom = true,
                            bool user = true, const std::vector<float>* ranges = nullptr,
                            double scan_age = 0) {
    const sensor_msgs::LaserScan msg = ros::native_scan(ranges ? *ranges : s.ranges,
                                                        player->now() - ::ros::Duration(scan_age));
    ros::LockstepPlayer::Inputs in;
    in.scan = scan ? &msg : nullptr;
    in.odom_and_user = &s;
    in.odom = odom;
    in.user = user;
    geometry_msgs::Twist out;
    EXPECT_TRUE(player->step(in, &out)) << "no cmd_vel: " << node->output();
    return out;
  }
  // A new node (and player) in place of the running one.
  void restart(const std::vector<std::string>& params = {}) {
    if (node) node->stop();
    if (spinner) spinner->stop();
    player.reset();
    start(params);
  }
  void TearDown() override {
    if (node) node->stop();
    if (spinner) spinner->stop();
  }
};

bool zero(const geometry_msgs::Twist& t) { return t.linear.x == 0 && t.angular.z == 0; }

TEST_F(AssistNodeTest, NeverPublishedInputsGiveZerosAtTheControlRate) {
  const ros::InputStep s = open_step();
  // Nothing, then each input but one: one cmd_vel (0, 0) per period. A new node each time, so
  // that the missing input has never been published.
  for (int missing = 0; missing < 4; ++missing) {
    restart();
    for (int k = 0; k < 8; ++k) {
      const geometry_msgs::Twist c =
          missing == 0 ? step(s, false, false, false)
                       : step(s, missing != 1, missing != 2, missing != 3);
      EXPECT_TRUE(zero(c)) << "missing " << missing << ", step " << k;
    }
  }
  EXPECT_GT(step(s).linear.x, 0.1);
}

TEST_F(AssistNodeTest, ScanStoppingStopsWithinTwoPeriodsAndOnlyFreshDataMovesAgain) {
  start();
  const ros::InputStep s = open_step();
  for (int k = 0; k < 5; ++k) step(s);
  ASSERT_GT(step(s).linear.x, 0.1);
  // The scan stops: the first period reuses the last scan (0.1 s old), the second holds.
  const geometry_msgs::Twist first = step(s, false);
  EXPECT_TRUE(zero(step(s, false)));
  (void)first;
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(zero(step(s, false))) << k;
  // An old scan arriving late is not fresh data.
  EXPECT_TRUE(zero(step(s, true, true, true, nullptr, 0.5)));
  // A fresh one is.
  EXPECT_GT(step(s).linear.x, 0.1);
}

TEST_F(AssistNodeTest, StaleZeroStampAndNanInputsHold) {
  start();
  const ros::InputStep s = open_step();
  for (int k = 0; k < 3; ++k) step(s);
  ASSERT_GT(step(s).linear.x, 0.1);
  EXPECT_TRUE(zero(step(s, true, true, true, nullptr, 0.3)));  // scan 0.3 s old
  EXPECT_GT(step(s).linear.x, 0.0);
  // A zero stamp.
  ros::LockstepPlayer::Inputs in;
  sensor_msgs::LaserScan msg = ros::native_scan(s.ranges, ::ros::Time(0));
  in.scan = &msg;
  in.odom_and_user = &s;
  geometry_msgs::Twist out;
  ASSERT_TRUE(player->step(in, &out));
  EXPECT_TRUE(zero(out));
  EXPECT_GT(step(s).linear.x, 0.0);
  // Odometry stamped in the future, then a NaN twist.
  msg = ros::native_scan(s.ranges, player->now());
  in.odom_stamp_offset = 1.0;
  ASSERT_TRUE(player->step(in, &out));
  EXPECT_TRUE(zero(out));
  ros::InputStep bad = s;
  bad.v = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(zero(step(bad)));
  EXPECT_TRUE(zero(step(bad)));
  EXPECT_GT(step(s).linear.x, 0.0);  // fresh valid odometry drives again
}

TEST_F(AssistNodeTest, MinusInfinityIsAnObstacleNaNIsNot) {
  start();
  const ros::InputStep s = open_step();
  for (int k = 0; k < 3; ++k) step(s);
  ASSERT_GT(step(s).linear.x, 0.1);
  // Something closer than range_min straight ahead: never dropped, the chair does not go on.
  std::vector<float> close = s.ranges;
  for (int i = 170; i < 190; ++i) close[i] = -kInf;
  double v = 1;
  for (int k = 0; k < 5; ++k) v = std::min(v, step(s, true, true, true, &close).linear.x);
  EXPECT_EQ(v, 0.0);
  // The same beams with no data (NaN): unknown, not an obstacle; the chair drives on.
  std::vector<float> unknown = s.ranges;
  for (int i = 170; i < 190; ++i) unknown[i] = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 10; ++k) step(s, true, true, true, &unknown);
  EXPECT_GT(step(s, true, true, true, &unknown).linear.x, 0.1);
}

// Plays `steps` with the scan of each as the layout `make` builds; returns the commands.
template <typename Make>
std::vector<geometry_msgs::Twist> play(AssistNodeTest& t, const std::vector<ros::InputStep>& steps,
                                       Make make) {
  std::vector<geometry_msgs::Twist> out;
  for (const ros::InputStep& s : steps) {
    const sensor_msgs::LaserScan msg = make(ros::native_scan(s.ranges, t.player->now()));
    ros::LockstepPlayer::Inputs in;
    in.scan = &msg;
    in.odom_and_user = &s;
    geometry_msgs::Twist c;
    EXPECT_TRUE(t.player->step(in, &c));
    out.push_back(c);
  }
  return out;
}

// The native scan seen by a LiDAR of another layout (angles of the message, float as it
// carries them, 0.02-30 m): each beam reads the native beam its direction falls in, nothing
// (+inf) beyond the native view.
sensor_msgs::LaserScan relayout(const sensor_msgs::LaserScan& n, double angle_min,
                                double increment, int count) {
  sensor_msgs::LaserScan w = n;
  w.angle_min = static_cast<float>(angle_min);
  w.angle_increment = static_cast<float>(increment);
  w.angle_max = w.angle_min + (count - 1) * w.angle_increment;
  w.range_min = 0.02f;
  w.range_max = 30.0f;
  w.ranges.assign(static_cast<size_t>(count), kInf);
  for (int k = 0; k < count; ++k) {
    // The direction as the node computes it from the message, bit for bit.
    double a = std::fmod(static_cast<double>(w.angle_min) + k * static_cast<double>(
                             w.angle_increment) + M_PI, 2 * M_PI);
    if (a < 0) a += 2 * M_PI;
    a -= M_PI;
    const double u = (a + M_PI / 2) / (M_PI / 360);
    if (u >= 0 && u < 360) w.ranges[k] = n.ranges[static_cast<int>(u)];
  }
  return w;
}

constexpr double kDeg = M_PI / 180;

TEST_F(AssistNodeTest, OtherScanLayoutsGiveTheNativeCommands) {
  const std::vector<ros::InputStep> steps = ros::record_closed_loop(
      kSource + "/worlds/eval/door_open.yaml", kPolicy, 1, 60);
  start();
  const auto native = play(*this, steps, [](const sensor_msgs::LaserScan& n) { return n; });
  // The in-process policy on the same inputs.
  deploy::Policy reference = deploy::Policy::load(kPolicy);
  for (size_t k = 0; k < steps.size(); ++k) {
    const ros::InputStep& s = steps[k];
    const deploy::Command c = reference.act_scan(s.ranges.data(), 360, s.v_user, s.omega_user,
                                                 s.v, s.omega);
    EXPECT_EQ(native[k].linear.x, c.v_ref) << k;
    EXPECT_EQ(native[k].angular.z, c.omega_ref) << k;
  }
  const std::vector<std::pair<std::string, std::function<sensor_msgs::LaserScan(
                                               const sensor_msgs::LaserScan&)>>>
      layouts{{"720 beams over 270 degrees",
               [](auto& n) { return relayout(n, -135 * kDeg, 270 * kDeg / 719, 720); }},
              {"1081 beams over 270 degrees, reversed",
               [](auto& n) { return relayout(n, 135 * kDeg, -270 * kDeg / 1080, 1081); }},
              {"360 beams over 180 degrees, reversed",
               [](auto& n) { return relayout(n, n.angle_max, -n.angle_increment, 360); }}};
  for (const auto& [name, make] : layouts) {
    restart();
    const auto got = play(*this, steps, make);
    for (size_t k = 0; k < steps.size(); ++k) {
      EXPECT_EQ(got[k].linear.x, native[k].linear.x) << name << ", step " << k;
      EXPECT_EQ(got[k].angular.z, native[k].angular.z) << name << ", step " << k;
    }
  }
}

TEST_F(AssistNodeTest, DiagnosticsSayWhyTheChairIsHeld) {
  std::mutex mutex;
  std::vector<diagnostic_msgs::DiagnosticStatus> seen;
  ::ros::Subscriber sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& st : m->status) seen.push_back(st);
      });
  start();
  const ros::InputStep s = open_step();
  const auto last = [&] {
    ::ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_FALSE(seen.empty());
    return seen.empty() ? diagnostic_msgs::DiagnosticStatus() : seen.back();
  };
  for (int k = 0; k < 25; ++k) step(s, false);  // 2.5 s of simulated time without a scan
  diagnostic_msgs::DiagnosticStatus st = last();
  EXPECT_EQ(st.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(st.message.find("scan: never received"), std::string::npos) << st.message;
  for (int k = 0; k < 25; ++k) step(s);
  st = last();
  EXPECT_EQ(st.level, diagnostic_msgs::DiagnosticStatus::OK);
  EXPECT_EQ(st.message, "driving");
  std::map<std::string, std::string> values;
  for (const auto& kv : st.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["policy file"], kPolicy);
  EXPECT_EQ(values["policy sha256"], deploy::load_actor(kPolicy).content_sha256);
  EXPECT_EQ(values["policy sha256"].size(), 64u);
  EXPECT_NEAR(std::stod(values["control rate (Hz)"]), 10, 1.5);  // per simulated second
  EXPECT_GT(std::stod(values["policy time mean (ms)"]), 0);
  for (const char* key : {"scan age (s)", "odom rate (Hz)", "held share", "guard changed share"})
    EXPECT_EQ(values.count(key), 1u) << key;
}

TEST(AssistNodeParams, BadParametersAreOneErrorLineAndExitTwo) {
  ::ros::NodeHandle nh;
  int heard = 0;
  ::ros::Subscriber sub = nh.subscribe<geometry_msgs::Twist>(
      "cmd_vel", 10, [&](const geometry_msgs::Twist::ConstPtr&) { ++heard; });
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  const std::string corrupt = ros_env->path("corrupt.h5");
  std::ofstream(corrupt) << "not an HDF5 file";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"_scan_timeout:=-1"}, "parameter ~scan_timeout: must be in (0, 10] s"},
      {{"_user_input:=keyboard"}, "parameter ~user_input: must be one of joy, twist"},
      {{"_joy_axis_linear:=fast"}, "parameter ~joy_axis_linear: must be an integer"},
      {{"_joy_axis_angular:=1"}, "parameter ~joy_axis_angular: same axis as joy_axis_linear"},
      {{"_scan_timout:=0.3"}, "parameter ~scan_timout: unknown parameter"},
      {{"_policy:=/nonexistent/actor.h5"}, "/nonexistent/actor.h5"},
      {{"_policy:=" + corrupt}, corrupt},
  };
  for (const auto& [params, expected] : cases) {
    auto node = start_node(params);
    const int code = node->wait(20);
    const std::string out = node->output();
    EXPECT_EQ(code, 2) << out;
    EXPECT_NE(out.find("cdds_assist_node: error: "), std::string::npos) << out;
    EXPECT_NE(out.find(expected), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  ::ros::WallDuration(0.3).sleep();
  EXPECT_EQ(heard, 0);
}

TEST_F(AssistNodeTest, TheSimulatedClockTicksOncePerPeriodAndFollowsJumps) {
  start();
  const ros::InputStep s = open_step();
  for (int k = 0; k < 3; ++k) step(s);
  ASSERT_GT(step(s).linear.x, 0.1);
  // Clock messages within a period are no tick; the one reaching the next period is.
  const int before = player->commands();
  for (int64_t dt_us : {80000, 50000, 20000, 500}) {
    ::ros::Time t;
    t.fromNSec(player->now().toNSec() - dt_us * 1000);
    player->publish_clock(t);
    ::ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(player->commands(), before);
  ASSERT_GT(step(s).linear.x, 0.1);
  EXPECT_EQ(player->commands(), before + 1);
  // The clock going back to where it started (a bag played in a loop) ticks at once, with
  // inputs of the new time the chair drives again; jumping 5 s ahead ticks at once too.
  for (long jump : {-6L, 50L}) {
    player->jump(jump);
    step(s);
    for (int k = 0; k < 3; ++k) EXPECT_GT(step(s).linear.x, 0.1) << "jump " << jump << ", " << k;
  }
}

TEST_F(AssistNodeTest, MasterGoingAwayKeepsTheConnectionsAndTheWatchdogs) {
  start();
  const ros::InputStep s = open_step();
  for (int k = 0; k < 3; ++k) step(s);
  ASSERT_GT(step(s).linear.x, 0.1);
  // Without a master, established connections go on: commands, and zeros when inputs stop.
  ros_env->stop_master();
  for (int k = 0; k < 5; ++k) EXPECT_GT(step(s).linear.x, 0.1) << k;
  step(s, false);
  EXPECT_TRUE(zero(step(s, false)));
  // A new master on the same port: the node lives on, on the same connections.
  ros_env->start_master();
  EXPECT_EQ(node->wait(0.5), -1);
  for (int k = 0; k < 3; ++k) step(s);
  EXPECT_GT(step(s).linear.x, 0.1);
}

}  // namespace
}  // namespace cdds::test
