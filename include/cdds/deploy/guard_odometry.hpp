// The footprint guard's odometry (its step 1): where the chair is, in the frame of the run's
// first observe(), from the measured speeds and the command the chair was given, under the
// motor model (motor_model.hpp). It also keeps the last poses, so that a late scan's returns
// go where the chair was when the LiDAR took it, the net distance driven forward (how far a
// back-up may go), and, with an odometry tolerance, the pose's sensitivity to scale errors of
// the measured speeds. Everything the guard remembers is placed by this pose.
#pragma once

#include <array>

#include "cdds/deploy/guard_spec.hpp"
#include "cdds/deploy/motor_model.hpp"

namespace cdds::deploy {

// A pose in the odometry frame: m, m, rad (headings accumulate: never wrapped).
struct OdomPose {
  double x = 0, y = 0, theta = 0;
};

// The pose's first-order sensitivity to a relative scale error of the measured forward speed
// (v_*) and of the rotational speed (w_*): m (x, y) and rad (theta) per unit of error.
struct PoseSensitivity {
  double v_x = 0, v_y = 0, v_theta = 0;
  double w_x = 0, w_y = 0, w_theta = 0;
};

class GuardOdometry {
 public:
  GuardOdometry() = default;
  // `control_period`: s between two observe() calls; `sensitivity`: whether to track
  // PoseSensitivity (an odometry tolerance is set).
  GuardOdometry(const ChairModel& chair, double control_period, bool sensitivity);

  // A new run: pose, speeds, command, history, distance driven and sensitivity to zero.
  void clear();
  // This period's measured speeds (m/s, rad/s): the pose moves over the last period from the
  // previous speeds to these (the first call of a run only records them), and joins the history.
  void observe(double v, double omega);
  // The command (m/s, rad/s) the chair follows from now (what apply() let through).
  void commanded(double v, double omega) {
    has_command_ = true;
    command_v_ = v;
    command_omega_ = omega;
  }
  // The chair was sent (v, omega) instead; no effect before the first commanded().
  void sent(double v, double omega) {
    if (!has_command_) return;
    command_v_ = v;
    command_omega_ = omega;
  }

  bool started() const { return has_speeds_; }  // observe() was called since clear()
  const OdomPose& pose() const { return pose_; }
  double v() const { return v_; }          // m/s, the last measured forward speed
  double omega() const { return omega_; }  // rad/s, the last measured rotational speed
  double driven() const { return driven_; }  // m, net distance forward since clear(), >= 0
  const PoseSensitivity& sensitivity() const { return sens_; }
  // The pose `periods` observe() calls ago (fractions between two calls' poses, linearly),
  // at most as far back as the history goes (the oldest pose there is early in a run).
  OdomPose pose_back(double periods) const;

 private:
  // Moves the pose over the last control period to the measured speeds (v, omega).
  void advance(double v, double omega);
  // With sensitivity: the pose's sensitivities after a step from `before`.
  void sensitivity_step(const OdomPose& before);

  ChairModel chair_;
  double period_ = 0.1;  // s
  MotorStep motor_;
  bool track_ = false;   // whether sens_ is kept
  OdomPose pose_;
  bool has_speeds_ = false;
  double v_ = 0, omega_ = 0;  // m/s, rad/s: the last measured speeds
  bool has_command_ = false;
  double command_v_ = 0, command_omega_ = 0;  // m/s, rad/s: the command followed
  double driven_ = 0;                         // m
  PoseSensitivity sens_;
  // The poses of the last kHistory observe() calls (a ring; a late scan's pose).
  static constexpr int kHistory = kMaxScanLatency + 1;
  std::array<OdomPose, kHistory> history_{};
  int head_ = 0, count_ = 0;
};

}  // namespace cdds::deploy
