#include "cdds/control/controller.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::control {

ControlOutput clip_to_limits(const ControlOutput& out, const SpeedLimits& limits) {
  ControlOutput c;
  c.v_ref = std::isnan(out.v_ref) ? 0.0 : std::clamp(out.v_ref, -limits.v_reverse, limits.v_max);
  c.omega_ref =
      std::isnan(out.omega_ref) ? 0.0 : std::clamp(out.omega_ref, -limits.omega_max, limits.omega_max);
  return c;
}

}  // namespace cdds::control
