// cdds_assist_node: the exported policy and its footprint guard as a ROS node (docs/ros.md).
// Subscribes scan, odom and joy (or user_cmd_vel); publishes cmd_vel from a timer at the
// policy's control period, (0, 0) whenever an input is missing, stale or unreadable
// (AssistCore); reports on /diagnostics. Under use_sim_time the tick follows /clock itself:
// roscpp's timer polls a simulated clock once a millisecond, which would add up to 1 ms.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Joy.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "cdds/core/error.hpp"
#include "cdds/io/yaml_reader.hpp"
#include "cdds/ros/assist_core.hpp"
#include "node_params.hpp"

namespace cdds::ros {
namespace {

struct NodeSettings {
  std::string policy_path;
  std::string user_input;  // "joy" or "twist"
  JoyMapping joy;
  AssistSettings assist;
  std::string base_frame;
  bool use_tf = false;
  double laser_yaw = 0;
  bool laser_flipped = false;
  double mount_tolerance = 0.05;
  bool below_min_is_close = true;
};

std::string positive(double x) { return x > 0 ? "" : "must be > 0"; }

NodeSettings read_settings(NodeParams& p, const deploy::PolicyMeta& meta) {
  NodeSettings s;
  s.user_input = p.text("user_input", "joy", {"joy", "twist"});
  s.joy.axis_linear = p.integer("joy_axis_linear", 1, 0, 63);
  s.joy.axis_angular = p.integer("joy_axis_angular", 0, 0, 63);
  s.joy.scale_linear = p.number("joy_scale_linear", meta.v_max,
                                [](double x) { return x != 0 ? "" : "must be non-zero"; });
  s.joy.scale_angular = p.number("joy_scale_angular", meta.omega_max,
                                 [](double x) { return x != 0 ? "" : "must be non-zero"; });
  s.joy.dead_zone = p.number("joy_dead_zone", 0.05, [](double x) {
    return x >= 0 && x < 1 ? "" : "must be in [0, 1)";
  });
  s.joy.deadman_button = p.integer("joy_deadman_button", -1, -1, 127);
  if (const std::string e = s.joy.error(); !e.empty()) throw InputError("parameter ~" + e);
  const auto timeout = [](double x) { return x > 0 && x <= 10 ? "" : "must be in (0, 10] s"; };
  s.assist.scan_timeout = p.number("scan_timeout", 0.2, timeout);
  s.assist.odom_timeout = p.number("odom_timeout", 0.2, timeout);
  s.assist.user_timeout = p.number("user_timeout", 0.5, timeout);
  s.assist.max_no_data_share = p.number("max_no_data_share", 0.5, [](double x) {
    return x >= 0 && x <= 1 ? "" : "must be in [0, 1]";
  });
  s.assist.compensate_scan_age = p.boolean("compensate_scan_age", true);
  s.base_frame = p.text("base_frame", "base_link");
  s.use_tf = p.boolean("use_tf", false);
  s.laser_yaw = p.number("laser_yaw", 0.0);
  s.laser_flipped = p.boolean("laser_flipped", false);
  s.mount_tolerance = p.number("mount_tolerance", 0.05, positive);
  s.below_min_is_close = p.text("below_range_min", "close", {"close", "no_data"}) == "close";
  return s;
}

// The FNV-1a hash of a file's bytes, for the diagnostics.
std::string file_hash(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return io::hash_hex(s.str());
}

// Counts and sums of one diagnostics window.
struct Window {
  int scans = 0, odoms = 0, users = 0, ticks = 0, computed = 0, guarded = 0, held = 0;
  double policy_sum = 0, policy_max = 0;
};

class AssistNode {
 public:
  AssistNode(::ros::NodeHandle& nh, ::ros::NodeHandle& pnh, NodeSettings s,
             deploy::Policy policy)
      : settings_(std::move(s)),
        core_(std::move(policy), settings_.assist),
        period_(core_.policy().meta().control_period),
        updater_(nh, pnh),
        hash_(file_hash(settings_.policy_path)) {
    mapped_.assign(static_cast<size_t>(core_.policy().meta().lidar_beams), 0.0f);
    const auto hints = ::ros::TransportHints().tcpNoDelay();
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    scan_sub_ = nh.subscribe("scan", 1, &AssistNode::on_scan, this, hints);
    odom_sub_ = nh.subscribe("odom", 1, &AssistNode::on_odom, this, hints);
    if (settings_.user_input == "joy")
      user_sub_ = nh.subscribe("joy", 1, &AssistNode::on_joy, this, hints);
    else
      user_sub_ = nh.subscribe("user_cmd_vel", 1, &AssistNode::on_twist, this, hints);
    if (settings_.use_tf) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    }
    updater_.setHardwareID("cdds");
    updater_.add("cdds_assist", this, &AssistNode::diagnose);
    if (::ros::Time::isSimTime())
      clock_sub_ = nh.subscribe("/clock", 1, &AssistNode::on_clock, this, hints);
    else
      timer_ = nh.createTimer(::ros::Duration(period_), &AssistNode::on_timer, this);
    last_diag_ = ::ros::Time::now();
  }

 private:
  void on_scan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    ++window_.scans;
    try {
      const ScanMapper& mapper = mapper_for(*msg);
      const ScanCounts counts = mapper.map(msg->ranges.data(), mapped_.data());
      core_.on_scan(mapped_.data(), counts, msg->header.stamp.toSec());
      scan_problem_.clear();
    } catch (const InputError& e) {
      report_scan_problem(e.what());
    }
  }

  // The mapper for this message's layout and frame, rebuilt when either changes.
  const ScanMapper& mapper_for(const sensor_msgs::LaserScan& msg) {
    ScanLayout layout{msg.angle_min, msg.angle_increment, static_cast<int>(msg.ranges.size()),
                      msg.range_min, msg.range_max};
    if (mapper_ && mapper_->layout().same_as(layout) && frame_ == msg.header.frame_id)
      return *mapper_;
    mapper_.reset();
    LaserMount mount{settings_.laser_yaw, settings_.laser_flipped};
    if (settings_.use_tf) mount = mount_from_tf(msg.header.frame_id);
    const std::string source = "scan (frame \"" + msg.header.frame_id + "\")";
    mapper_ = std::make_unique<ScanMapper>(layout, msg.angle_max, mount, core_.policy().meta(),
                                           settings_.below_min_is_close, source);
    frame_ = msg.header.frame_id;
    ROS_INFO("cdds_assist_node: scan of %d beams from %.1f to %.1f degrees (frame \"%s\") mapped "
             "onto the policy's %d beams",
             layout.count, msg.angle_min * 180 / M_PI, msg.angle_max * 180 / M_PI,
             frame_.c_str(), mapper_->policy_beams());
    return *mapper_;
  }

  // The laser's yaw and orientation in base_frame from TF; InputError if there is no
  // transform or the laser is not where the policy's LiDAR was.
  LaserMount mount_from_tf(const std::string& frame) {
    geometry_msgs::TransformStamped t;
    try {
      t = tf_buffer_->lookupTransform(settings_.base_frame, frame, ::ros::Time(0));
    } catch (const tf2::TransformException& e) {
      throw InputError("scan: no transform " + settings_.base_frame + " -> " + frame + ": " +
                       e.what());
    }
    const std::string e = check_mount(t.transform.translation.x, t.transform.translation.y,
                                      core_.policy().meta().chair, settings_.mount_tolerance);
    if (!e.empty()) throw InputError("scan: " + e);
    const auto& q = t.transform.rotation;
    tf2::Matrix3x3 m(tf2::Quaternion(q.x, q.y, q.z, q.w));
    LaserMount mount;
    mount.flipped = m[2][2] < 0;  // the laser's z axis points down
    mount.yaw = std::atan2(m[1][0], m[0][0]);
    if (std::abs(m[2][2]) < 0.99)
      throw InputError("scan: the laser is tilted (its z axis " + std::to_string(m[2][2]) +
                       " from vertical), a 2D scan cannot be mapped");
    return mount;
  }

  void report_scan_problem(const std::string& why) {
    core_.scan_invalid(why);
    if (why != scan_problem_) ROS_ERROR("cdds_assist_node: %s", why.c_str());
    scan_problem_ = why;
    mapper_.reset();  // a later message rebuilds it (the TF may have arrived)
  }

  void on_odom(const nav_msgs::Odometry::ConstPtr& msg) {
    ++window_.odoms;
    if (!msg->child_frame_id.empty() && msg->child_frame_id != settings_.base_frame) {
      core_.odom_invalid("odom: child_frame_id \"" + msg->child_frame_id +
                         "\", expected base_frame \"" + settings_.base_frame + "\"");
      return;
    }
    core_.on_odom(msg->twist.twist.linear.x, msg->twist.twist.angular.z,
                  msg->header.stamp.toSec());
  }

  void on_joy(const sensor_msgs::Joy::ConstPtr& msg) {
    ++window_.users;
    UserCommand c;
    std::string why;
    const deploy::PolicyMeta& m = core_.policy().meta();
    if (!joy_command(settings_.joy, msg->axes, msg->buttons, m.v_max, m.omega_max, &c, &why)) {
      core_.user_invalid(why);
      return;
    }
    const bool engaged =
        settings_.joy.deadman_button < 0 || msg->buttons[settings_.joy.deadman_button] != 0;
    core_.on_user(c, engaged, ::ros::Time::now().toSec());
  }

  void on_twist(const geometry_msgs::Twist::ConstPtr& msg) {
    ++window_.users;
    const deploy::PolicyMeta& m = core_.policy().meta();
    const double v = msg->linear.x, w = msg->angular.z;
    if (!std::isfinite(v) || !std::isfinite(w)) {
      core_.user_invalid("user_cmd_vel: non-finite twist");
      return;
    }
    core_.on_user({std::min(std::max(v, 0.0), m.v_max), std::min(std::max(w, -m.omega_max),
                                                                  m.omega_max)},
                  true, ::ros::Time::now().toSec());
  }

  void on_timer(const ::ros::TimerEvent&) { tick(::ros::Time::now()); }

  // The simulated clock's own timer: a tick when the clock reaches the next period (then one
  // period on, or one period after now if the clock jumped ahead), at once if it went back.
  // Time 0 is no clock yet, as for roscpp's timer.
  void on_clock(const rosgraph_msgs::Clock::ConstPtr& msg) {
    const ::ros::Time now = msg->clock;
    if (now.isZero()) return;
    if (next_tick_.isZero() || now < last_clock_) next_tick_ = now;
    last_clock_ = now;
    if (now < next_tick_) return;
    next_tick_ += ::ros::Duration(period_);
    if (next_tick_ <= now) next_tick_ = now + ::ros::Duration(period_);
    tick(now);
  }

  void tick(const ::ros::Time& now) {
    const TickResult r = core_.tick(now.toSec());
    geometry_msgs::Twist out;
    out.linear.x = r.v;
    out.angular.z = r.omega;
    cmd_pub_.publish(out);
    last_ = r;
    ++window_.ticks;
    if (r.computed) {
      ++window_.computed;
      window_.guarded += r.guarded;
      window_.policy_sum += r.policy_seconds;
      window_.policy_max = std::max(window_.policy_max, r.policy_seconds);
    }
    if (r.hold != Hold::kDriving) ++window_.held;
    if (r.hold != last_hold_) log_transition(r);
    last_hold_ = r.hold;
    updater_.update();
  }

  void log_transition(const TickResult& r) {
    if (r.hold == Hold::kDriving) {
      ROS_INFO("cdds_assist_node: driving%s", r.restarted ? " (policy restarted)" : "");
      return;
    }
    const InputState& in = r.hold == Hold::kScan ? r.scan : r.hold == Hold::kOdom ? r.odom : r.user;
    ROS_WARN("cdds_assist_node: holding the chair (%s): %s", hold_name(r.hold),
             in.why.empty() ? hold_name(r.hold) : in.why.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    // Rates per second of the node's clock (simulated time under use_sim_time).
    const double dt = std::max((::ros::Time::now() - last_diag_).toSec(), 1e-6);
    const Window w = window_;
    window_ = {};
    last_diag_ = ::ros::Time::now();
    using diagnostic_msgs::DiagnosticStatus;
    const TickResult& r = last_;
    if (w.ticks == 0) {
      stat.summary(DiagnosticStatus::ERROR, "no control tick since the last report");
    } else if (r.hold == Hold::kScan || r.hold == Hold::kOdom || r.hold == Hold::kClockZero) {
      const InputState& in = r.hold == Hold::kScan ? r.scan : r.odom;
      stat.summaryf(DiagnosticStatus::ERROR, "holding: %s",
                    r.hold == Hold::kClockZero ? "no clock" : in.why.c_str());
    } else if (r.hold == Hold::kUser) {
      stat.summaryf(DiagnosticStatus::WARN, "holding: %s", r.user.why.c_str());
    } else {
      stat.summary(DiagnosticStatus::OK, r.hold == Hold::kDeadman ? "idle (dead-man released)"
                                                                   : "driving");
    }
    stat.add("scan age (s)", r.scan.age);
    stat.add("odom age (s)", r.odom.age);
    stat.add("user command age (s)", r.user.age);
    stat.add("scan rate (Hz)", w.scans / dt);
    stat.add("odom rate (Hz)", w.odoms / dt);
    stat.add("user command rate (Hz)", w.users / dt);
    stat.add("control rate (Hz)", w.ticks / dt);
    stat.add("held share", w.ticks ? static_cast<double>(w.held) / w.ticks : 1.0);
    stat.add("policy time mean (ms)", w.computed ? 1e3 * w.policy_sum / w.computed : 0.0);
    stat.add("policy time max (ms)", 1e3 * w.policy_max);
    stat.add("guard changed share", w.computed ? static_cast<double>(w.guarded) / w.computed : 0.0);
    stat.add("policy file", settings_.policy_path);
    // The checksum load_actor verified (docs/formats.md, "Checksums"); a file written before
    // checksums has none, and its bytes' FNV-1a hash stands in.
    const std::string& sha = core_.policy().model().content_sha256;
    stat.add("policy sha256", sha.empty() ? "none (file hash fnv1a64 " + hash_ + ")" : sha);
    stat.add("policy git revision", core_.policy().meta().git_revision);
    if (!scan_problem_.empty()) stat.add("scan problem", scan_problem_);
  }

  NodeSettings settings_;
  AssistCore core_;
  double period_;
  diagnostic_updater::Updater updater_;
  std::string hash_;
  ::ros::Publisher cmd_pub_;
  ::ros::Subscriber scan_sub_, odom_sub_, user_sub_, clock_sub_;
  ::ros::Timer timer_;
  ::ros::Time next_tick_, last_clock_;  // the simulated clock's ticks
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<ScanMapper> mapper_;
  std::string frame_;
  std::vector<float> mapped_;
  std::string scan_problem_;
  TickResult last_;
  Hold last_hold_ = Hold::kDriving;
  Window window_;
  ::ros::Time last_diag_;
};

}  // namespace
}  // namespace cdds::ros

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a pipe or file at once
  ::ros::init(argc, argv, "cdds_assist_node");
  ::ros::NodeHandle nh, pnh("~");
  std::unique_ptr<cdds::ros::AssistNode> node;
  try {
    cdds::ros::NodeParams params(pnh);
    const std::string path = params.text("policy", "");
    if (path.empty()) throw cdds::InputError("parameter ~policy: required (an exported actor.h5)");
    cdds::deploy::Policy policy = cdds::deploy::Policy::load(path);
    cdds::ros::NodeSettings s = cdds::ros::read_settings(params, policy.meta());
    s.policy_path = path;
    params.allow("diagnostic_period");
    params.finish();
    const cdds::deploy::PolicyMeta m = policy.meta();
    node = std::make_unique<cdds::ros::AssistNode>(nh, pnh, std::move(s), std::move(policy));
    ROS_INFO("cdds_assist_node: %s: %d beams over %.0f degrees, guard %s, cmd_vel every %.3f s",
             path.c_str(), m.lidar_beams, m.lidar_fov * 180 / M_PI,
             m.guard.horizon > 0 ? "on" : "off", m.control_period);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds_assist_node: error: %s\n", e.what());
    return 2;
  }
  ::ros::spin();
  return 0;
}
