#include "lockstep.hpp"

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Joy.h>

#include <cmath>
#include <limits>
#include <memory>

#include "cdds/core/rng.hpp"
#include "cdds/deploy/policy.hpp"
#include "cdds/eval/driver.hpp"
#include "cdds/eval/runner.hpp"
#include "cdds/eval/scenario.hpp"
#include "cdds/sim/simulation.hpp"

namespace cdds::ros {

namespace {
constexpr int64_t kStartNs = 1000000000;  // the first step's time, as cdds_sim_node's
constexpr int64_t kPeriodNs = 100000000;  // 0.1 s
}  // namespace

std::vector<InputStep> record_closed_loop(const std::string& world, const std::string& policy_path,
                                          int runs, int max_steps) {
  const eval::Scenario sc = eval::load_scenario(world, {});
  auto chair = std::make_shared<const sim::ChairSpec>();
  auto lidar = std::make_shared<const sim::LidarSpec>();
  sim::Simulation sim(sc.world, chair, lidar);
  std::vector<eval::Point> route;
  for (const sim::Vec2& p : sc.world->route) route.push_back({p.x, p.y});
  eval::Driver driver(sc.driver, route);
  deploy::Policy policy = deploy::Policy::load(policy_path);
  std::vector<InputStep> steps;
  for (int run = 0; run < runs; ++run) {
    const uint64_t seed = eval::run_seed(1, sc.name, run);
    sim.reset(derive_seed(seed, 0));
    driver.reset(derive_seed(seed, 1));
    policy.reset();
    for (int k = 0; k < max_steps; ++k) {
      const sim::Pose pose = sim.pose();
      const eval::UserCommand u = driver.command({pose.x, pose.y, pose.theta},
                                                 chair->control_period);
      InputStep s;
      s.ranges = sim.scan();
      s.v = sim.v();
      s.omega = sim.omega();
      s.v_user = static_cast<float>(u.v);  // as a Joy axis carries it
      s.omega_user = static_cast<float>(u.omega);
      const deploy::Command c = policy.act_scan(s.ranges.data(), static_cast<int>(s.ranges.size()),
                                                s.v_user, s.omega_user, s.v, s.omega);
      steps.push_back(std::move(s));
      sim.step(c.v_ref, c.omega_ref);
      if (sim.collided() || sc.world->goal.contains({sim.pose().x, sim.pose().y})) break;
    }
  }
  return steps;
}

sensor_msgs::LaserScan native_scan(const std::vector<float>& ranges, const ::ros::Time& stamp,
                                   const std::string& frame) {
  const sim::LidarSpec l;
  sensor_msgs::LaserScan scan;
  scan.header.stamp = stamp;
  scan.header.frame_id = frame;
  const double inc = l.fov / l.beams;
  scan.angle_min = -l.fov / 2 + inc / 2;
  scan.angle_increment = inc;
  scan.angle_max = scan.angle_min + (l.beams - 1) * inc;
  scan.range_min = l.range_min;
  scan.range_max = l.range_max;
  scan.ranges.resize(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i)
    scan.ranges[i] = ranges[i] >= l.range_max ? std::numeric_limits<float>::infinity() : ranges[i];
  return scan;
}

LockstepPlayer::LockstepPlayer(::ros::NodeHandle& nh) {
  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 1);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 1);
  joy_pub_ = nh.advertise<sensor_msgs::Joy>("joy", 1);
  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
  cmd_sub_ = nh.subscribe("cmd_vel", 10, &LockstepPlayer::on_cmd, this,
                          ::ros::TransportHints().tcpNoDelay());
}

bool LockstepPlayer::wait_for_node(double timeout_s) {
  const ::ros::WallTime until = ::ros::WallTime::now() + ::ros::WallDuration(timeout_s);
  while (::ros::WallTime::now() < until) {
    if (scan_pub_.getNumSubscribers() > 0 && odom_pub_.getNumSubscribers() > 0 &&
        joy_pub_.getNumSubscribers() > 0 && clock_pub_.getNumSubscribers() > 0 &&
        cmd_sub_.getNumPublishers() > 0)
      return true;
    ::ros::WallDuration(0.01).sleep();
  }
  return false;
}

void LockstepPlayer::start_clock() {
  for (int i = 0; i < 6; ++i) {
    rosgraph_msgs::Clock c;
    c.clock.fromNSec(kStartNs - kPeriodNs);
    clock_pub_.publish(c);
    ::ros::WallDuration(0.05).sleep();
  }
}

::ros::Time LockstepPlayer::now() const {
  ::ros::Time t;
  t.fromNSec(kStartNs + kPeriodNs * step_);
  return t;
}

void LockstepPlayer::publish_clock(const ::ros::Time& t) {
  rosgraph_msgs::Clock c;
  c.clock = t;
  clock_pub_.publish(c);
}

int LockstepPlayer::commands() {
  std::lock_guard<std::mutex> lock(mutex_);
  return cmds_;
}

void LockstepPlayer::on_cmd(const geometry_msgs::Twist::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++cmds_;
  last_ = *msg;
  last_time_ = ::ros::WallTime::now();
}

bool LockstepPlayer::step(const Inputs& in, geometry_msgs::Twist* out, double* latency) {
  const ::ros::Time t = now();
  if (in.odom_and_user && in.odom) {
    nav_msgs::Odometry odom;
    odom.header.stamp = t + ::ros::Duration(in.odom_stamp_offset);
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.twist.twist.linear.x = in.odom_and_user->v;
    odom.twist.twist.angular.z = in.odom_and_user->omega;
    odom_pub_.publish(odom);
  }
  if (in.odom_and_user && in.user) {
    sensor_msgs::Joy joy;
    joy.header.stamp = t;
    joy.axes = {static_cast<float>(in.odom_and_user->omega_user),
                static_cast<float>(in.odom_and_user->v_user)};
    joy_pub_.publish(joy);
  }
  // With a settle time, the scan goes out with the others and the clock after the pause (every
  // input has arrived when the node's timer fires); without, the scan goes out right before the
  // clock, and the latency counts from it.
  if (settle_ > 0) {
    if (in.scan) scan_pub_.publish(*in.scan);
    ::ros::WallDuration(settle_).sleep();
  }
  int before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before = cmds_;
  }
  const ::ros::WallTime sent = ::ros::WallTime::now();
  if (settle_ <= 0 && in.scan) scan_pub_.publish(*in.scan);
  rosgraph_msgs::Clock c;
  c.clock = t + ::ros::Duration(0.001);
  clock_pub_.publish(c);
  ++step_;
  const ::ros::WallTime until = sent + ::ros::WallDuration(2.0);
  while (::ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (cmds_ > before) {
        *out = last_;
        if (latency) *latency = (last_time_ - sent).toSec();
        return true;
      }
    }
    ::ros::WallDuration(0.00002).sleep();
  }
  return false;
}

}  // namespace cdds::ros
