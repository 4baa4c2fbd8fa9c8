// The footprint guard's prediction of a command's motion (predicted_path.hpp).
#include "cdds/deploy/predicted_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdds::deploy {

namespace {

// The footprint may move at most this fraction of the margin between two prediction samples.
constexpr double kSampleFraction = 0.5;
constexpr int kMaxPerUpdate = 5;  // prediction samples per motor update, at most
constexpr double kStopped = 1e-3;  // rad/s: a wheel speed the prediction counts as stopped

}  // namespace

PredictedPath::PredictedPath(const ChairModel& chair, const GuardContext& context,
                             const GuardSpec& spec)
    : chair_(chair),
      period_(context.control_period),
      horizon_(spec.horizon),
      margin_(spec.margin),
      motor_(chair, context.control_period / chair.motor_steps) {
  for (std::vector<double>* p : {&x_, &y_, &th_, &c_, &s_})
    p->assign(static_cast<size_t>(kMaxSamples), 0.0);
}

int PredictedPath::predict(double v, double omega, double v_now, double omega_now) {
  const ChairModel& c = chair_;
  const double half_diag = std::hypot(c.length / 2, c.width / 2);
  const double h = period_ / c.motor_steps;  // s between two motor updates
  // Fast enough sampling: the footprint moves at most kSampleFraction * margin per sample.
  const double speed = std::max(std::abs(v), std::abs(v_now)) +
                       std::max(std::abs(omega), std::abs(omega_now)) * half_diag;
  const double step = std::max(kSampleFraction * std::max(margin_, 0.01), 1e-3);
  const int per_update =
      std::min(kMaxPerUpdate, std::max(1, static_cast<int>(std::ceil(speed * h / step))));
  const int hold_updates = static_cast<int>(std::ceil(horizon_ / h - 1e-9));
  // Wheel speeds (rad/s) from (V, Omega): w_R = (V + Omega d) / R, w_L = (V - Omega d) / R.
  double right = (v_now + omega_now * c.half_track) / c.wheel_radius;
  double left = (v_now - omega_now * c.half_track) / c.wheel_radius;
  double hold_left = 0, hold_right = 0;
  wheel_references(v, omega, c, &hold_left, &hold_right);
  double x = 0, y = 0, th = 0;
  int n = 0;
  trig_ready_ = 0;
  for (int k = 0; n + per_update <= kMaxSamples; ++k) {
    const bool holding = k < hold_updates;  // then braking: command (0, 0)
    if (!holding && std::abs(right) < kStopped && std::abs(left) < kStopped) break;
    right = respond(right, holding ? hold_right : 0.0, motor_);
    left = respond(left, holding ? hold_left : 0.0, motor_);
    const double vk = (right + left) * c.wheel_radius / 2;
    const double wk = (right - left) * c.wheel_radius / (2 * c.half_track);
    const double x0 = x, y0 = y, th0 = th, c0 = std::cos(th0), s0 = std::sin(th0);
    for (int j = 1; j <= per_update; ++j) {  // samples along this update's motion
      x = x0;
      y = y0;
      th = th0;
      move(vk, wk, h * j / per_update, c0, s0, &x, &y, &th);
      x_[static_cast<size_t>(n)] = x;
      y_[static_cast<size_t>(n)] = y;
      th_[static_cast<size_t>(n)] = th;
      ++n;
    }
  }
  return n;
}

void PredictedPath::trig(int n) {
  for (; trig_ready_ < n; ++trig_ready_) {
    const size_t k = static_cast<size_t>(trig_ready_);
    const double th = th_[k];
    c_[k] = std::cos(th);
    s_[k] = std::sin(th);
  }
}

void PredictedPath::box(int k0, int k1, double* lo_x, double* hi_x, double* lo_y,
                        double* hi_y) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  *lo_x = *lo_y = kInf;
  *hi_x = *hi_y = -kInf;
  for (int k = k0; k < k1; ++k) {
    const size_t q = static_cast<size_t>(k);
    *lo_x = std::min(*lo_x, x_[q]);
    *hi_x = std::max(*hi_x, x_[q]);
    *lo_y = std::min(*lo_y, y_[q]);
    *hi_y = std::max(*hi_y, y_[q]);
  }
}

}  // namespace cdds::deploy
