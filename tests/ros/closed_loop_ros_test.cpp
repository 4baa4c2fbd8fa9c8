// The simulator and the assist node closing the loop over a real master (the launch file a
// user runs), and the assist node against a rosbag: the same commands as the in-process policy,
// and a replay in real time with its stop-time thresholds.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <memory>
#include <sstream>

#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <visualization_msgs/MarkerArray.h>
#include <sensor_msgs/Joy.h>

#include "cdds/deploy/policy.hpp"
#include "lockstep.hpp"
#include "ros_harness.hpp"
#include "support/run_command.hpp"

namespace cdds::test {
namespace {

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(ros_env = new RosEnvironment);
const std::string kSource = CDDS_SOURCE_DIR;
const std::string kPolicy = kSource + "/policies/cdds_default.h5";

// A ROS package folder for roslaunch: the source's launch files and package.xml, and the built
// nodes, wherever the build is.
std::string package_path() {
  namespace fs = std::filesystem;
  const fs::path root = ros_env->path("pkg"), pkg = root / "cdds";
  fs::create_directories(pkg / "bin");
  fs::copy_file(kSource + "/package.xml", pkg / "package.xml", fs::copy_options::overwrite_existing);
  if (!fs::exists(pkg / "launch")) fs::create_directory_symlink(kSource + "/launch", pkg / "launch");
  if (!fs::exists(pkg / "policies"))
    fs::create_directory_symlink(kSource + "/policies", pkg / "policies");
  for (const std::string b : {CDDS_ASSIST_NODE, CDDS_SIM_NODE}) {
    const fs::path link = pkg / "bin" / fs::path(b).filename();
    if (!fs::exists(link)) fs::create_symlink(b, link);
  }
  return root.string();
}

// Runs sim_assist.launch on a world in lockstep; the sim node's result line.
std::string launch_closed_loop(const std::string& world, const std::string& user) {
  const std::string result = ros_env->path(world + ".result");
  setenv("ROS_PACKAGE_PATH", package_path().c_str(), 1);
  Process launch({"roslaunch", "cdds", "sim_assist.launch",
                  "world:=" + kSource + "/worlds/eval/" + world + ".yaml", "user:=" + user,
                  "lockstep:=true", "real_time_factor:=0", "result_file:=" + result},
                 ros_env->path(world + ".launch.log"));
  const int code = launch.wait(150);
  EXPECT_GE(code, 0) << "roslaunch did not end: " << launch.output();
  return slurp(result);
}

TEST(ClosedLoop, DoorOpenReachesTheGoal) {
  const std::string r = launch_closed_loop("door_open", "joy");
  EXPECT_EQ(r.rfind("door_open goal ", 0), 0u) << r;
}

TEST(ClosedLoop, CorridorReachesTheGoal) {
  const std::string r = launch_closed_loop("corridor", "joy");
  EXPECT_EQ(r.rfind("corridor goal ", 0), 0u) << r;
}

TEST(ClosedLoop, LockstepLoopIsTheEvaluationsRun) {
  // With the user's command as a Twist (no joystick dead zone), the ROS loop is cdds eval's
  // loop: the same run ends at the same time.
  const std::string r = launch_closed_loop("door_open", "twist");
  const std::string out = ros_env->path("eval");
  const CommandResult e = run_cdds("eval --controllers cdds --policy " + kPolicy +
                                   " --world worlds/eval/door_open.yaml --runs 1 --threads 1 "
                                   "--widths 0.81:0.81:0.1 --out " + out);
  ASSERT_EQ(e.exit_code, 0) << e.output;
  std::istringstream csv(slurp(out + "/results.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  // controller,scenario,door_width,sweep,run,seed,outcome,success,collisions,end_time,...
  std::vector<std::string> f;
  std::stringstream rs(row);
  for (std::string x; std::getline(rs, x, ',');) f.push_back(x);
  ASSERT_GT(f.size(), 9u) << row;
  ASSERT_EQ(f[6], "goal") << row;
  std::ostringstream expected;
  expected << "door_open goal t=" << std::fixed << std::setprecision(1) << std::stod(f[9]) << " ";
  EXPECT_EQ(r.rfind(expected.str(), 0), 0u) << r << " vs eval " << row;
}

// Writes a bag of recorded closed-loop inputs (scan, odom, joy) at `stamp0` + 0.1 s per step;
// with `scan_until` >= 0, scans stop after that many steps.
void write_bag(const std::string& path, const std::vector<ros::InputStep>& steps,
               const ::ros::Time& stamp0, int scan_until = -1) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (size_t k = 0; k < steps.size(); ++k) {
    const ::ros::Time t = stamp0 + ::ros::Duration(0.1 * static_cast<double>(k));
    const ros::InputStep& s = steps[k];
    if (scan_until < 0 || static_cast<int>(k) < scan_until)
      bag.write("scan", t, ros::native_scan(s.ranges, t));
    nav_msgs::Odometry odom;
    odom.header.stamp = t;
    odom.child_frame_id = "base_link";
    odom.twist.twist.linear.x = s.v;
    odom.twist.twist.angular.z = s.omega;
    bag.write("odom", t, odom);
    sensor_msgs::Joy joy;
    joy.header.stamp = t;
    joy.axes = {static_cast<float>(s.omega_user), static_cast<float>(s.v_user)};
    bag.write("joy", t, joy);
  }
}

TEST(Rosbag, NodeCommandsEqualTheInProcessPolicyBitForBit) {
  const std::vector<ros::InputStep> rec = ros::record_closed_loop(
      kSource + "/worlds/eval/door_into_corridor.yaml", kPolicy, 1, 150);
  const std::string path = ros_env->path("session.bag");
  ::ros::Time t0;
  t0.fromNSec(1000000000);
  write_bag(path, rec, t0);

  // Read the bag back: these are the inputs, for the node and for the reference.
  std::vector<ros::InputStep> steps;
  std::vector<sensor_msgs::LaserScan> scans;
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::map<::ros::Time, ros::InputStep> by_time;
    std::map<::ros::Time, sensor_msgs::LaserScan> scan_by_time;
    for (const rosbag::MessageInstance& m : view) {
      ros::InputStep& s = by_time[m.getTime()];
      if (auto scan = m.instantiate<sensor_msgs::LaserScan>()) {
        s.ranges = scan->ranges;
        scan_by_time[m.getTime()] = *scan;
      } else if (auto odom = m.instantiate<nav_msgs::Odometry>()) {
        s.v = odom->twist.twist.linear.x;
        s.omega = odom->twist.twist.angular.z;
      } else if (auto joy = m.instantiate<sensor_msgs::Joy>()) {
        s.omega_user = joy->axes[0];
        s.v_user = joy->axes[1];
      }
    }
    for (auto& [t, s] : by_time) steps.push_back(s), scans.push_back(scan_by_time[t]);
  }
  ASSERT_EQ(steps.size(), rec.size());

  ::ros::NodeHandle nh;
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::LockstepPlayer player(nh);
  Process node({CDDS_ASSIST_NODE, "__name:=cdds_assist_bag", "_policy:=" + kPolicy,
                "_joy_dead_zone:=0"},
               ros_env->path("bag_node.log"));
  ASSERT_TRUE(player.wait_for_node(20)) << node.output();
  player.start_clock();
  deploy::Policy reference = deploy::Policy::load(kPolicy);
  int guarded = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    sensor_msgs::LaserScan scan = scans[k];
    scan.header.stamp = player.now();
    ros::LockstepPlayer::Inputs in;
    in.scan = &scan;
    in.odom_and_user = &steps[k];
    geometry_msgs::Twist out;
    ASSERT_TRUE(player.step(in, &out)) << node.output();
    const ros::InputStep& s = steps[k];
    const deploy::Command c = reference.act_scan(s.ranges.data(), 360, s.v_user, s.omega_user,
                                                 s.v, s.omega);
    guarded += reference.guarded();
    EXPECT_EQ(out.linear.x, c.v_ref) << "step " << k;
    EXPECT_EQ(out.angular.z, c.omega_ref) << "step " << k;
  }
  RecordProperty("guarded_steps", guarded);
}

TEST(SimNode, PublishesThePeoplesPosesAndMarkers) {
  // The lobby: 2 standing people and the flows' 10 initial ones, each a pose in the odometry
  // frame and two markers (body, velocity) after a DELETEALL; the people walk.
  ::ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<geometry_msgs::PoseArray> poses;
  std::vector<size_t> markers;
  int deletes = 0;
  ::ros::Subscriber ps = nh.subscribe<geometry_msgs::PoseArray>(
      "people", 100, [&](const geometry_msgs::PoseArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        poses.push_back(*m);
      });
  ::ros::Subscriber ms = nh.subscribe<visualization_msgs::MarkerArray>(
      "people_markers", 100, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        markers.push_back(m->markers.size());
        if (!m->markers.empty() && m->markers[0].action == visualization_msgs::Marker::DELETEALL)
          ++deletes;
      });
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  Process sim({CDDS_SIM_NODE, "__name:=cdds_sim_people", "_world:=" + kSource +
                   "/worlds/people/lobby_yield.yaml", "_user:=none", "_real_time_factor:=4"},
              ros_env->path("sim_people.log"));
  const ::ros::WallTime deadline = ::ros::WallTime::now() + ::ros::WallDuration(60);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (poses.size() >= 20 && markers.size() >= 20) break;
    }
    ASSERT_LT(::ros::WallTime::now(), deadline) << sim.output();
    ::ros::WallDuration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  const geometry_msgs::PoseArray& first = poses.front();
  EXPECT_EQ(first.header.frame_id, "odom");
  EXPECT_EQ(first.poses.size(), 12u);
  for (const size_t n : markers) EXPECT_EQ(n % 2, 1u) << "a DELETEALL and two per person";
  EXPECT_EQ(deletes, static_cast<int>(markers.size()));
  EXPECT_EQ(markers.front(), 1 + 2 * first.poses.size());
  // Someone walked: a pose moved between the first message and the last.
  double moved = 0;
  const geometry_msgs::PoseArray& last = poses.back();
  for (size_t i = 0; i < std::min(first.poses.size(), last.poses.size()); ++i)
    moved = std::max(moved, std::hypot(last.poses[i].position.x - first.poses[i].position.x,
                                       last.poses[i].position.y - first.poses[i].position.y));
  EXPECT_GT(moved, 0.1);
}

TEST(Rosbag, ReplayInRealTimeStopsWhenTheScanDies) {
  // 8 s of a drive in open space; the scan dies at 5 s, odometry and joystick go on. Played by
  // `rosbag play --clock` at real time, the node's commands are timed on the bag's clock.
  ros::InputStep s;
  s.ranges.assign(360, std::numeric_limits<float>::infinity());
  for (int i = 150; i < 210; ++i) s.ranges[i] = 5.0f;
  s.v = 0.5;
  s.v_user = 0.6f;
  const std::vector<ros::InputStep> steps(80, s);
  const std::string path = ros_env->path("replay.bag");
  ::ros::Time t0;
  t0.fromNSec(1000000000);
  const int scan_until = 50;
  write_bag(path, steps, t0, scan_until);
  const double scan_death = 1.0 + 0.1 * (scan_until - 1);  // the last scan's stamp (s)

  ::ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<std::pair<double, double>> cmds;  // (bag time, v)
  ::ros::Subscriber sub = nh.subscribe<geometry_msgs::Twist>(
      "cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        cmds.push_back({::ros::Time::now().toSec(), m->linear.x});
      });
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  Process node({CDDS_ASSIST_NODE, "__name:=cdds_assist_replay", "_policy:=" + kPolicy},
               ros_env->path("replay_node.log"));
  while (sub.getNumPublishers() == 0) ::ros::WallDuration(0.01).sleep();
  Process play({"rosbag", "play", "--clock", "-q", "-d", "1", path},
               ros_env->path("rosbag_play.log"));
  ASSERT_EQ(play.wait(60), 0) << play.output();
  ::ros::WallDuration(0.3).sleep();
  std::lock_guard<std::mutex> lock(mutex);
  // While every input lived (from 0.5 s after the start to the scan's death): no false stop.
  int alive = 0, held = 0;
  double stopped_at = -1;
  for (const auto& [t, v] : cmds) {
    if (t > 1.5 && t <= scan_death) {
      ++alive;
      held += v == 0;
    }
    if (t > scan_death && v == 0 && stopped_at < 0) stopped_at = t;
    if (t > scan_death + 0.3) {
      EXPECT_EQ(v, 0.0) << "moving at " << t;
    }
  }
  ASSERT_GT(alive, 25);
  const double held_share = static_cast<double>(held) / alive;
  ASSERT_GE(stopped_at, 0) << "never stopped";
  const double time_to_stop = stopped_at - scan_death;
  RecordProperty("time_to_stop_s", std::to_string(time_to_stop));
  RecordProperty("held_share_alive", std::to_string(held_share));
  EXPECT_EQ(held, 0) << "false stops while every input lived";
  EXPECT_LE(time_to_stop, 0.3) << "stop after the scan died";
  std::printf("replay: %zu commands, held %d of %d while alive, stopped %.3f s after the last scan\n",
              cmds.size(), held, alive, time_to_stop);
}

}  // namespace
}  // namespace cdds::test
