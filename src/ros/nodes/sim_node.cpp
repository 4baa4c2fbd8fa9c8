// cdds_sim_node: the Box2D simulator as a ROS world, what Gazebo was in the paper (docs/ros.md).
// Each control period it publishes the LiDAR's scan, the odometry, TF (odom -> base_link ->
// laser) and /clock, optionally the simulated user's command (the evaluation's driver along the
// world's route) on joy or user_cmd_vel, then steps the chair with the last cmd_vel. It reports
// collisions and the goal on `sim_event` and in a log line.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Joy.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"
#include "cdds/eval/driver.hpp"
#include "cdds/eval/runner.hpp"
#include "cdds/eval/scenario.hpp"
#include "cdds/sim/simulation.hpp"
#include "node_params.hpp"

namespace cdds::ros {
namespace {

// Exit codes with exit_on_end.
constexpr int kExitGoal = 0, kExitCollision = 1, kExitTimeLimit = 3;
// The simulated clock starts here (s): time 0 means "no clock yet" to ROS nodes.
constexpr int64_t kClockStartNs = 1000000000;
// /clock goes out this long after the step's sensor stamps, so that a node's timer on the
// control period's grid fires at every step whatever its phase's rounding (s).
constexpr double kClockLead = 0.001;

struct SimSettings {
  std::string world;
  std::string user;  // "joy", "twist" or "none"
  int seed = 1, run = 0;
  double real_time_factor = 1.0;
  bool lockstep = false;
  double lockstep_timeout = 1.0;
  double cmd_timeout = 0.5;
  double time_limit = 0;  // s, 0 = the scenario's
  bool exit_on_end = false;
  std::string result_file;
  std::string odom_frame, base_frame, laser_frame;
  sim::LidarSpec lidar;
  bool lidar_reversed = false;     // ranges published left to right (negative increment)
  bool lidar_upside_down = false;  // the laser frame rolled by pi (TF says so)
  int joy_axis_linear = 1, joy_axis_angular = 0;
  double joy_scale_linear = 1.0, joy_scale_angular = 1.0;
  int joy_deadman_button = -1;
};

SimSettings read_settings(NodeParams& p) {
  SimSettings s;
  s.world = p.text("world", "");
  if (s.world.empty()) throw InputError("parameter ~world: required (a world file)");
  s.user = p.text("user", "joy", {"joy", "twist", "none"});
  s.seed = p.integer("seed", 1, 0, 1 << 30);
  s.run = p.integer("run", 0, 0, 1 << 20);
  s.real_time_factor = p.number("real_time_factor", 1.0, [](double x) {
    return x >= 0 && x <= 1000 ? "" : "must be in [0, 1000] (0: as fast as possible)";
  });
  s.lockstep = p.boolean("lockstep", false);
  const auto pos = [](double x) { return x > 0 ? "" : "must be > 0"; };
  s.lockstep_timeout = p.number("lockstep_timeout", 1.0, pos);
  s.cmd_timeout = p.number("cmd_timeout", 0.5, pos);
  s.time_limit = p.number("time_limit", 0.0, [](double x) { return x >= 0 ? "" : "must be >= 0"; });
  s.exit_on_end = p.boolean("exit_on_end", false);
  s.result_file = p.text("result_file", "");
  s.odom_frame = p.text("odom_frame", "odom");
  s.base_frame = p.text("base_frame", "base_link");
  s.laser_frame = p.text("laser_frame", "laser");
  s.lidar.beams = p.integer("lidar_beams", s.lidar.beams, 1, 100000);
  s.lidar.fov = p.number("lidar_fov_deg", 180.0, [](double x) {
    return x > 0 && x <= 360 ? "" : "must be in (0, 360]";
  }) * M_PI / 180;
  s.lidar.noise_sigma = p.number("lidar_noise", s.lidar.noise_sigma,
                                 [](double x) { return x >= 0 ? "" : "must be >= 0"; });
  s.lidar_reversed = p.boolean("lidar_reversed", false);
  s.lidar_upside_down = p.boolean("lidar_upside_down", false);
  s.joy_axis_linear = p.integer("joy_axis_linear", 1, 0, 63);
  s.joy_axis_angular = p.integer("joy_axis_angular", 0, 0, 63);
  const auto nonzero = [](double x) { return x != 0 ? "" : "must be non-zero"; };
  s.joy_scale_linear = p.number("joy_scale_linear", 1.0, nonzero);
  s.joy_scale_angular = p.number("joy_scale_angular", 1.0, nonzero);
  s.joy_deadman_button = p.integer("joy_deadman_button", -1, -1, 127);
  return s;
}

class SimNode {
 public:
  SimNode(::ros::NodeHandle& nh, SimSettings s) : s_(std::move(s)) {
    if (s_.user == "none") {
      world_ = std::make_shared<const sim::WorldSpec>(sim::load_world(s_.world));
      name_ = world_->name;
    } else {
      scenario_ = eval::load_scenario(s_.world, {});
      world_ = scenario_->world;
      name_ = scenario_->name;
      std::vector<eval::Point> route;
      for (const sim::Vec2& p : world_->route) route.push_back({p.x, p.y});
      driver_ = std::make_unique<eval::Driver>(scenario_->driver, route);
    }
    if (s_.time_limit == 0) s_.time_limit = scenario_ ? scenario_->time_limit : 60;
    chair_ = std::make_shared<const sim::ChairSpec>();
    sim_ = std::make_unique<sim::Simulation>(world_, chair_,
                                             std::make_shared<const sim::LidarSpec>(s_.lidar));
    const uint64_t seed = eval::run_seed(static_cast<uint64_t>(s_.seed), name_, s_.run);
    sim_->reset(derive_seed(seed, 0));
    if (driver_) driver_->reset(derive_seed(seed, 1));
    dt_ = ::ros::Duration(chair_->control_period);

    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 1);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 1);
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
    event_pub_ = nh.advertise<std_msgs::String>("sim_event", 10, true);
    if (world_->people.any()) {  // the people's true poses, for programs and for RViz
      people_pub_ = nh.advertise<geometry_msgs::PoseArray>("people", 1);
      markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("people_markers", 1);
    }
    if (s_.user == "joy") user_pub_ = nh.advertise<sensor_msgs::Joy>("joy", 1);
    if (s_.user == "twist") user_pub_ = nh.advertise<geometry_msgs::Twist>("user_cmd_vel", 1);
    cmd_sub_ = nh.subscribe("cmd_vel", 1, &SimNode::on_cmd, this,
                            ::ros::TransportHints().tcpNoDelay());
    publish_static_tf();
  }

  // Steps until the end (with exit_on_end) or shutdown; returns the exit code.
  int run() {
    ROS_INFO("cdds_sim_node: %s (%s), user %s, %s, time limit %.0f s", name_.c_str(),
             s_.world.c_str(), s_.user.c_str(),
             s_.lockstep ? "lockstep" : "free-running", s_.time_limit);
    start_clock();
    ::ros::WallTime deadline = ::ros::WallTime::now();
    const ::ros::WallDuration wall_dt(s_.real_time_factor > 0 ? dt_.toSec() / s_.real_time_factor
                                                              : 0.0);
    while (::ros::ok()) {
      const ::ros::Time t = now();
      publish_sensors(t);
      ::ros::WallDuration(0.002).sleep();  // the sensors reach the nodes before the clock
      ::ros::spinOnce();                   // a late command of the last period is not this one's
      const int before = cmds_;
      publish_clock(t + ::ros::Duration(kClockLead));
      if (s_.lockstep) wait_for_command(before);
      if (wall_dt.toSec() > 0) {
        deadline += wall_dt;
        const ::ros::WallTime w = ::ros::WallTime::now();
        if (deadline > w) (deadline - w).sleep();
        else deadline = w;
      }
      ::ros::spinOnce();
      const bool fresh = has_cmd_ && (t - cmd_time_).toSec() <= s_.cmd_timeout;
      sim_->step(fresh ? cmd_v_ : 0.0, fresh ? cmd_omega_ : 0.0);
      ++step_;
      if (const int code = check_end(); code >= 0 && s_.exit_on_end) return code;
    }
    return 0;
  }

 private:
  void publish_clock(const ::ros::Time& t) {
    rosgraph_msgs::Clock c;
    c.clock = t;
    clock_pub_.publish(c);
  }

  // Sets every node's clock one period before the first step, so that what they receive at the
  // first step has a non-zero time; in lockstep, first waits for a node publishing cmd_vel.
  void start_clock() {
    if (s_.lockstep) {
      ROS_INFO("cdds_sim_node: waiting for a cmd_vel publisher");
      while (::ros::ok() && cmd_sub_.getNumPublishers() == 0) ::ros::WallDuration(0.01).sleep();
    }
    const ::ros::WallTime until = ::ros::WallTime::now() + ::ros::WallDuration(0.3);
    while (::ros::ok() && ::ros::WallTime::now() < until) {
      publish_clock(now() - dt_);
      ::ros::WallDuration(0.05).sleep();
    }
    ::ros::spinOnce();
    has_cmd_ = false;  // what came before the first step is not a command for it
  }

  ::ros::Time now() const {
    return ::ros::Time().fromNSec(kClockStartNs + dt_.toNSec() * step_);
  }

  void on_cmd(const geometry_msgs::Twist::ConstPtr& msg) {
    ++cmds_;
    const double v = msg->linear.x, w = msg->angular.z;
    if (!std::isfinite(v) || !std::isfinite(w)) return;  // the motors keep the last good one
    cmd_v_ = v;
    cmd_omega_ = w;
    cmd_time_ = now();
    has_cmd_ = true;
  }

  void wait_for_command(int before) {
    const ::ros::WallTime give_up = ::ros::WallTime::now() + ::ros::WallDuration(s_.lockstep_timeout);
    while (::ros::ok() && cmds_ == before && ::ros::WallTime::now() < give_up) {
      ::ros::spinOnce();
      if (cmds_ == before) ::ros::WallDuration(0.0001).sleep();
    }
    if (cmds_ == before) ROS_WARN_THROTTLE(5, "cdds_sim_node: no cmd_vel within lockstep_timeout");
  }

  void publish_static_tf() {
    geometry_msgs::TransformStamped t;
    t.header.stamp = now();
    t.header.frame_id = s_.base_frame;
    t.child_frame_id = s_.laser_frame;
    t.transform.translation.x = s_.lidar.mount_x;
    t.transform.translation.y = s_.lidar.mount_y;
    tf2::Quaternion q;
    q.setRPY(s_.lidar_upside_down ? M_PI : 0.0, 0, 0);
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    t.transform.rotation.w = q.w();
    static_tf_.sendTransform(t);
  }

  // Every person in the world: a PoseArray (position, facing their heading) in the odometry frame
  // (the simulator's world frame), and for RViz a cylinder per person (purple: yields to the
  // chair, brown: ignores it) with an arrow along their velocity; a marker of a person who left
  // is deleted (DELETEALL first, so the array is always the whole crowd).
  void publish_people(const ::ros::Time& t) {
    geometry_msgs::PoseArray poses;
    poses.header.stamp = t;
    poses.header.frame_id = s_.odom_frame;
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker clear;
    clear.header = poses.header;
    clear.action = visualization_msgs::Marker::DELETEALL;
    markers.markers.push_back(clear);
    for (const sim::PersonState& p : sim_->crowd().people()) {
      if (!p.active) continue;
      tf2::Quaternion q;
      q.setRPY(0, 0, p.heading);
      geometry_msgs::Pose pose;
      pose.position.x = p.position.x;
      pose.position.y = p.position.y;
      pose.orientation.x = q.x();
      pose.orientation.y = q.y();
      pose.orientation.z = q.z();
      pose.orientation.w = q.w();
      poses.poses.push_back(pose);
      visualization_msgs::Marker body;
      body.header = poses.header;
      body.ns = "people";
      body.id = p.id;
      body.type = visualization_msgs::Marker::CYLINDER;
      body.action = visualization_msgs::Marker::ADD;
      body.pose = pose;
      body.pose.position.z = 0.85;
      body.scale.x = body.scale.y = 2 * p.radius;
      body.scale.z = 1.7;
      const bool yields = p.reacts == sim::Reaction::kYield;
      body.color.r = yields ? 0.48f : 0.75f;
      body.color.g = yields ? 0.2f : 0.43f;
      body.color.b = yields ? 0.58f : 0.16f;
      body.color.a = 0.8f;
      markers.markers.push_back(body);
      visualization_msgs::Marker arrow = body;
      arrow.ns = "people_velocity";
      arrow.type = visualization_msgs::Marker::ARROW;
      arrow.pose.position.z = 1.0;
      arrow.scale.x = std::max(0.05, std::hypot(p.velocity.x, p.velocity.y));
      arrow.scale.y = arrow.scale.z = 0.08;
      markers.markers.push_back(arrow);
    }
    people_pub_.publish(poses);
    markers_pub_.publish(markers);
  }

  void publish_sensors(const ::ros::Time& t) {
    const sim::Pose pose = sim_->pose();
    tf2::Quaternion q;
    q.setRPY(0, 0, pose.theta);

    geometry_msgs::TransformStamped tf;
    tf.header.stamp = t;
    tf.header.frame_id = s_.odom_frame;
    tf.child_frame_id = s_.base_frame;
    tf.transform.translation.x = pose.x;
    tf.transform.translation.y = pose.y;
    tf.transform.rotation.x = q.x();
    tf.transform.rotation.y = q.y();
    tf.transform.rotation.z = q.z();
    tf.transform.rotation.w = q.w();
    tf_.sendTransform(tf);

    nav_msgs::Odometry odom;
    odom.header.stamp = t;
    odom.header.frame_id = s_.odom_frame;
    odom.child_frame_id = s_.base_frame;
    odom.pose.pose.position.x = pose.x;
    odom.pose.pose.position.y = pose.y;
    odom.pose.pose.orientation = tf.transform.rotation;
    odom.twist.twist.linear.x = sim_->v();
    odom.twist.twist.angular.z = sim_->omega();
    odom_pub_.publish(odom);

    // The simulator's beam 0 looks right (chair angle `first`). Reversed, the array runs
    // left to right; upside down, the laser's angles are the chair's mirrored.
    const sim::LidarSpec& l = s_.lidar;
    const std::vector<float>& r = sim_->scan();
    sensor_msgs::LaserScan scan;
    scan.header.stamp = t;
    scan.header.frame_id = s_.laser_frame;
    const double inc = l.fov / l.beams;
    const double first = -l.fov / 2 + inc / 2;
    const bool negative = s_.lidar_reversed != s_.lidar_upside_down;
    scan.angle_min = negative ? -first : first;
    scan.angle_increment = negative ? -inc : inc;
    scan.angle_max = scan.angle_min + (l.beams - 1) * scan.angle_increment;
    scan.scan_time = chair_->control_period;
    scan.range_min = l.range_min;
    scan.range_max = l.range_max;
    const size_t n = r.size();
    scan.ranges.resize(n);
    for (size_t i = 0; i < n; ++i) {  // nothing hit: REP 117's no return
      const float x = r[s_.lidar_reversed ? n - 1 - i : i];
      scan.ranges[i] = x >= l.range_max ? std::numeric_limits<float>::infinity() : x;
    }
    scan_pub_.publish(scan);
    if (world_->people.any()) publish_people(t);

    if (!driver_) return;
    const eval::UserCommand u = driver_->command({pose.x, pose.y, pose.theta},
                                                 chair_->control_period);
    if (s_.user == "twist") {
      geometry_msgs::Twist cmd;
      cmd.linear.x = u.v;
      cmd.angular.z = u.omega;
      user_pub_.publish(cmd);
    } else {
      sensor_msgs::Joy joy;
      joy.header.stamp = t;
      joy.axes.assign(static_cast<size_t>(std::max(s_.joy_axis_linear, s_.joy_axis_angular) + 1),
                      0.0f);
      joy.axes[s_.joy_axis_linear] = static_cast<float>(u.v / s_.joy_scale_linear);
      joy.axes[s_.joy_axis_angular] = static_cast<float>(u.omega / s_.joy_scale_angular);
      if (s_.joy_deadman_button >= 0) {
        joy.buttons.assign(static_cast<size_t>(s_.joy_deadman_button) + 1, 0);
        joy.buttons[s_.joy_deadman_button] = 1;
      }
      user_pub_.publish(joy);
    }
  }

  // -1 while the run goes on; else the exit code, reported once.
  int check_end() {
    const sim::Pose p = sim_->pose();
    const double t = sim_->time();
    char line[256];
    int code = -1;
    if (sim_->collided()) {
      std::snprintf(line, sizeof line, "collision t=%.1f x=%.3f y=%.3f", t, p.x, p.y);
      code = kExitCollision;
    } else if (world_->goal.contains({p.x, p.y})) {
      std::snprintf(line, sizeof line, "goal t=%.1f x=%.3f y=%.3f", t, p.x, p.y);
      code = kExitGoal;
    } else if (t >= s_.time_limit - 1e-9) {
      std::snprintf(line, sizeof line, "time_limit t=%.1f x=%.3f y=%.3f", t, p.x, p.y);
      code = kExitTimeLimit;
    }
    if (code < 0 || ended_) return ended_ ? end_code_ : -1;
    ended_ = true;
    end_code_ = code;
    if (code == kExitCollision) ROS_ERROR("cdds_sim_node: %s: %s", name_.c_str(), line);
    else ROS_INFO("cdds_sim_node: %s: %s", name_.c_str(), line);
    std_msgs::String e;
    e.data = line;
    event_pub_.publish(e);
    if (!s_.result_file.empty())
      std::ofstream(s_.result_file) << name_ << " " << line << " steps=" << step_ << "\n";
    return code;
  }

  SimSettings s_;
  std::optional<eval::Scenario> scenario_;
  std::shared_ptr<const sim::WorldSpec> world_;
  std::string name_;
  std::shared_ptr<const sim::ChairSpec> chair_;
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<eval::Driver> driver_;
  ::ros::Duration dt_;
  int64_t step_ = 0;
  ::ros::Publisher people_pub_, markers_pub_;
  ::ros::Publisher scan_pub_, odom_pub_, clock_pub_, event_pub_, user_pub_;
  ::ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  int cmds_ = 0;
  bool has_cmd_ = false;
  double cmd_v_ = 0, cmd_omega_ = 0;
  ::ros::Time cmd_time_;
  bool ended_ = false;
  int end_code_ = -1;
};

}  // namespace
}  // namespace cdds::ros

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a pipe or file at once
  ::ros::init(argc, argv, "cdds_sim_node");
  ::ros::NodeHandle nh, pnh("~");
  std::unique_ptr<cdds::ros::SimNode> node;
  try {
    cdds::ros::NodeParams params(pnh);
    cdds::ros::SimSettings s = cdds::ros::read_settings(params);
    params.finish();
    node = std::make_unique<cdds::ros::SimNode>(nh, std::move(s));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds_sim_node: error: %s\n", e.what());
    return 2;
  }
  return node->run();
}
