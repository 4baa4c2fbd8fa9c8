// The motor update's constants (motor_model.hpp); the model's functions are inline there.
#include "cdds/deploy/motor_model.hpp"

#include <cmath>

namespace cdds::deploy {

MotorStep::MotorStep(const ChairModel& c, double dt)
    : lag(c.motor_tau > 0),
      decay(lag ? std::exp(-dt / c.motor_tau) : 0.0),
      limit(c.wheel_accel_max * dt),
      speed_max(c.wheel_speed_max) {}

}  // namespace cdds::deploy
