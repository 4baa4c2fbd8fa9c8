// The chair's motion as the simulator produces it, for the guard's odometry and prediction:
// a command's wheel speed references (Eqs. 1-2, clamped as the motors clamp them), one motor
// update of each wheel (first-order lag, acceleration and speed limits), and the pose's motion
// between two updates. Kept apart so that odometry (what the chair did) and prediction (what a
// command would do) follow one model. Small functions, inline: they run in the inner loops.
#pragma once

#include <algorithm>
#include <cmath>

#include "cdds/deploy/guard_spec.hpp"

namespace cdds::deploy {

// One motor update of the chair's motor model (ChairModel, dt = control_period / motor_steps),
// its constants taken once.
struct MotorStep {
  MotorStep() = default;
  MotorStep(const ChairModel& c, double dt);
  bool lag = false;        // motor_tau > 0
  double decay = 0;        // exp(-dt / motor_tau)
  double limit = 0;        // rad/s, the most a wheel's speed changes in one update
  double speed_max = 0;    // rad/s
};

// Moves the pose (x, y m; theta rad) along the arc of constant (v m/s, omega rad/s) for dt s.
inline void integrate(double v, double omega, double dt, double* x, double* y, double* theta) {
  const double dth = omega * dt;
  if (std::abs(dth) < 1e-9) {
    *x += v * dt * std::cos(*theta);
    *y += v * dt * std::sin(*theta);
  } else {
    const double r = v / omega;
    *x += r * (std::sin(*theta + dth) - std::sin(*theta));
    *y -= r * (std::cos(*theta + dth) - std::cos(*theta));
  }
  *theta += dth;
}

// Moves the pose (x, y m; theta rad) as the simulator's sub-step does: dt seconds straight
// along the heading at (v m/s, omega rad/s)'s start, of cosine and sine (c, s), the heading
// turning at omega meanwhile.
inline void move(double v, double omega, double dt, double c, double s, double* x, double* y,
                 double* theta) {
  *x += v * dt * c;
  *y += v * dt * s;
  *theta += omega * dt;
}

// The wheel speed references (rad/s) of a command (m/s, rad/s), clamped as the motors clamp
// them: w_R = (V + Omega d) / R, w_L = (V - Omega d) / R.
inline void wheel_references(double v, double omega, const ChairModel& c, double* left,
                             double* right) {
  const double limit = c.wheel_speed_max;
  *left = std::min(std::max((v - omega * c.half_track) / c.wheel_radius, -limit), limit);
  *right = std::min(std::max((v + omega * c.half_track) / c.wheel_radius, -limit), limit);
}

// One wheel's next speed (rad/s) under the motor model over one motor update: first-order lag
// toward the reference (rad/s), the change limited to accel * dt, the speed to
// [-speed_max, speed_max].
inline double respond(double w, double reference, const MotorStep& m) {
  const double next = m.lag ? reference + (w - reference) * m.decay : reference;
  const double moved = w + std::min(std::max(next - w, -m.limit), m.limit);
  return std::min(std::max(moved, -m.speed_max), m.speed_max);
}

}  // namespace cdds::deploy
