// The footprint guard's prediction of the chair's motion (its step 4): a command (v, omega)
// held for `horizon` seconds and then braked to a stop (command (0, 0)), each wheel's speed
// approaching its reference as the simulator's motors do (motor_model.hpp, motor_steps updates
// per period), starting from the measured speeds. The poses of O are sampled between the
// updates, in the current chair frame, often enough that the footprint moves at most half the
// margin from one to the next. Scratch for one path at a time; allocated at construction.
#pragma once

#include <vector>

#include "cdds/deploy/guard_spec.hpp"
#include "cdds/deploy/motor_model.hpp"

namespace cdds::deploy {

class PredictedPath {
 public:
  static constexpr int kMaxSamples = 1000;  // poses of one path at most

  PredictedPath() = default;
  PredictedPath(const ChairModel& chair, const GuardContext& context, const GuardSpec& spec);

  // Predicts (v, omega) (m/s, rad/s) from the measured speeds (v_now m/s, omega_now rad/s);
  // returns how many poses it holds (0 when already at rest and braking).
  int predict(double v, double omega, double v_now, double omega_now);
  // Makes c() and s() valid for the first n poses of the last predict().
  void trig(int n);
  // The bounding box (m, current chair frame) of O at poses k0 to k1 - 1.
  void box(int k0, int k1, double* lo_x, double* hi_x, double* lo_y, double* hi_y) const;

  // Pose k of the last predict(): O (m ahead, m left, current chair frame), heading (rad) and,
  // once trig(k + 1), the heading's cosine and sine.
  double x(int k) const { return x_[static_cast<size_t>(k)]; }
  double y(int k) const { return y_[static_cast<size_t>(k)]; }
  double theta(int k) const { return th_[static_cast<size_t>(k)]; }
  double c(int k) const { return c_[static_cast<size_t>(k)]; }
  double s(int k) const { return s_[static_cast<size_t>(k)]; }

 private:
  ChairModel chair_;
  double period_ = 0.1;   // s, control period
  double horizon_ = 0;    // s
  double margin_ = 0.03;  // m
  MotorStep motor_;
  std::vector<double> x_, y_, th_, c_, s_;  // kMaxSamples each
  int trig_ready_ = 0;  // poses whose cosine and sine are taken
};

}  // namespace cdds::deploy
