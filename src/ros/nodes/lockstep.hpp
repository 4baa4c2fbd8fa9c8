// Driving cdds_assist_node one control period at a time, for its tests and its latency
// benchmark: inputs recorded from an in-process closed loop (the simulator, the evaluation's
// driver and the policy, as `cdds eval` runs them), then played to the node over ROS with a
// simulated clock, one cmd_vel awaited per period.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

namespace cdds::ros {

// One control period's inputs: the scan (the simulator's layout: beam 0 on the right; +inf =
// no return), the measured speeds and the user's command.
struct InputStep {
  std::vector<float> ranges;  // m
  double v = 0, omega = 0;            // m/s, rad/s, measured
  double v_user = 0, omega_user = 0;  // m/s, rad/s
};

// Steps of `runs` closed-loop runs of a world (each to its end or `max_steps`), the policy at
// `policy_path` driving, the user's command rounded to float as a Joy axis carries it.
std::vector<InputStep> record_closed_loop(const std::string& world, const std::string& policy_path,
                                          int runs, int max_steps);

// The simulator's scan as a LaserScan of its own layout (360 beams over 180 degrees).
sensor_msgs::LaserScan native_scan(const std::vector<float>& ranges, const ::ros::Time& stamp,
                                   const std::string& frame = "laser");

class LockstepPlayer {
 public:
  // Advertises scan, odom, joy and /clock and subscribes cmd_vel on `nh`'s namespace.
  explicit LockstepPlayer(::ros::NodeHandle& nh);
  // Waits (wall time) until the node is connected both ways; false on timeout.
  bool wait_for_node(double timeout_s);
  // Sets the clock one period before start_time, as cdds_sim_node does.
  void start_clock();

  // Publishes what `scan`, `odom` and `joy` hold (each optional), then the clock at the next
  // period, and waits for one cmd_vel (false on timeout). `latency` gets the wall time (s) from
  // the scan's publishing (with a settle time: the clock's) to the command's arrival.
  struct Inputs {
    const sensor_msgs::LaserScan* scan = nullptr;
    const InputStep* odom_and_user = nullptr;  // odometry and joystick from a step
    bool odom = true, user = true;
    double odom_stamp_offset = 0;  // s added to the odometry's stamp
  };
  bool step(const Inputs& in, geometry_msgs::Twist* out, double* latency = nullptr);
  // The time of the next step (s) and the period (s).
  ::ros::Time now() const;
  double period() const { return 0.1; }
  // How long to wait between the inputs and the clock (s): 0 publishes at once.
  void set_settle(double s) { settle_ = s; }
  // Moves the next step `periods` on (negative: back, as a rosbag played in a loop does).
  void jump(long periods) { step_ += periods; }
  // Publishes the clock at `t` alone; the number of commands received so far.
  void publish_clock(const ::ros::Time& t);
  int commands();

 private:
  void on_cmd(const geometry_msgs::Twist::ConstPtr& msg);

  ::ros::Publisher scan_pub_, odom_pub_, joy_pub_, clock_pub_;
  ::ros::Subscriber cmd_sub_;
  std::mutex mutex_;
  int cmds_ = 0;
  geometry_msgs::Twist last_;
  ::ros::WallTime last_time_;
  long step_ = 0;
  double settle_ = 0.003;
};

}  // namespace cdds::ros
