// The guard's odometry (guard_odometry.hpp): the pose from the measured speeds and the command
// followed, under the motor model, and the history of poses a late scan is placed by.
#include "cdds/deploy/guard_odometry.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::deploy {

GuardOdometry::GuardOdometry(const ChairModel& chair, double control_period, bool sensitivity)
    : chair_(chair),
      period_(control_period),
      motor_(chair, control_period / chair.motor_steps),
      track_(sensitivity) {}

void GuardOdometry::clear() {
  pose_ = OdomPose{};
  has_speeds_ = false;
  v_ = omega_ = 0;
  has_command_ = false;
  command_v_ = command_omega_ = 0;
  driven_ = 0;
  sens_ = PoseSensitivity{};
  count_ = 0;
}

void GuardOdometry::observe(double v, double omega) {
  if (has_speeds_) {
    advance(v, omega);
    driven_ = std::max(0.0, driven_ + (v_ + v) / 2 * period_);
  }
  v_ = v;
  omega_ = omega;
  has_speeds_ = true;
  head_ = (head_ + 1) % kHistory;
  history_[static_cast<size_t>(head_)] = pose_;
  count_ = std::min(count_ + 1, kHistory);
}

OdomPose GuardOdometry::pose_back(double periods) const {
  periods = std::min(periods, static_cast<double>(count_ - 1));
  const int newer = static_cast<int>(std::floor(periods));
  const double w = periods - newer;  // toward the pose one call older
  const int then = (head_ - newer + kHistory) % kHistory;
  OdomPose p = history_[static_cast<size_t>(then)];
  if (w > 0) {
    const OdomPose& before = history_[static_cast<size_t>((then - 1 + kHistory) % kHistory)];
    p.x += w * (before.x - p.x);
    p.y += w * (before.y - p.y);
    p.theta += w * (before.theta - p.theta);  // headings accumulate: no wrap between them
  }
  return p;
}

void GuardOdometry::sensitivity_step(const OdomPose& before) {
  // First order in the scale errors: a forward-speed error stretches the step (dx, dy); a
  // rotational one stretches its turn and swings the step by half of it. Each step also turns
  // the motion after it by the heading's own sensitivity.
  const double dx = pose_.x - before.x, dy = pose_.y - before.y;
  const double dth = pose_.theta - before.theta;
  sens_.v_x += dx - sens_.v_theta * dy;
  sens_.v_y += dy + sens_.v_theta * dx;
  sens_.w_x += -(sens_.w_theta + dth / 2) * dy;
  sens_.w_y += (sens_.w_theta + dth / 2) * dx;
  sens_.w_theta += dth;
}

void GuardOdometry::advance(double v, double omega) {
  if (!has_command_) {  // before the first command: the mean of the two measured speeds
    const OdomPose before = pose_;
    integrate((v_ + v) / 2, (omega_ + omega) / 2, period_, &pose_.x, &pose_.y, &pose_.theta);
    if (track_) sensitivity_step(before);
    return;
  }
  // The wheels go from the previous measured speeds toward the command's references under the
  // motor model, corrected linearly in time so that they end at the speeds measured now.
  // Wheel speeds (rad/s) at the start, measured now, and their references (Eqs. 1-2).
  const double radius = chair_.wheel_radius, d = chair_.half_track;
  const double left0 = (v_ - omega_ * d) / radius, right0 = (v_ + omega_ * d) / radius;
  const double left1 = (v - omega * d) / radius, right1 = (v + omega * d) / radius;
  double ref_left = 0, ref_right = 0;
  wheel_references(command_v_, command_omega_, chair_, &ref_left, &ref_right);
  const int steps = chair_.motor_steps;
  const double h = period_ / steps;
  // Where the motor model ends, so that its path can be corrected to end at the measurement.
  double left = left0, right = right0;
  for (int k = 0; k < steps; ++k) {
    left = respond(left, ref_left, motor_);
    right = respond(right, ref_right, motor_);
  }
  const double fix_left = left1 - left, fix_right = right1 - right;
  left = left0;
  right = right0;
  for (int k = 1; k <= steps; ++k) {
    left = respond(left, ref_left, motor_);
    right = respond(right, ref_right, motor_);
    const double share = static_cast<double>(k) / steps;
    const double l = left + share * fix_left, r = right + share * fix_right;
    const OdomPose before = pose_;
    move((l + r) * radius / 2, (r - l) * radius / (2 * d), h, std::cos(pose_.theta),
         std::sin(pose_.theta), &pose_.x, &pose_.y, &pose_.theta);
    if (track_) sensitivity_step(before);
  }
}

}  // namespace cdds::deploy
