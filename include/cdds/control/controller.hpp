// A driving-assistance controller maps what the chair senses and what the user asks for to the
// speed references sent to the motors. BRS (pass-through), VFH+ and the trained policy (CDDS)
// implement it; the evaluation suite drives all of them through the same scenarios.
#pragma once

#include <string>
#include <vector>

namespace cdds::control {

// The LiDAR's geometry, needed to turn beam indices into angles.
struct LidarGeometry {
  int beams = 360;             // number of beams
  double fov = 3.14159265358979323846;  // field of view (rad), centred on the chair's heading
  double range_min = 0.05;     // (m)
  double range_max = 6.0;      // (m); a beam that hits nothing reads range_max
  // Beam i points at angle -fov/2 + (i + 0.5) * fov / beams (rad, counter-clockwise from the
  // heading, so beam 0 looks right).
  double angle(int i) const { return -fov / 2 + (i + 0.5) * fov / beams; }
};

struct ControlInput {
  const std::vector<float>* scan = nullptr;  // ranges (m), `beams` values, beam 0 on the right
  LidarGeometry lidar;
  double v_user = 0;       // user's forward speed command (m/s)
  double omega_user = 0;   // user's rotational speed command (rad/s), positive = left
  double v_chair = 0;      // measured forward speed (m/s)
  double omega_chair = 0;  // measured rotational speed (rad/s)
  double dt = 0.1;         // control period (s)
  // How old the scan is by its stamp (s), as a ROS node reads it off the scan's header; < 0
  // unknown (the policy then assumes its deploy.guard.scan_latency). Default -1
  double scan_age = -1;
};

struct ControlOutput {
  double v_ref = 0;      // forward speed reference (m/s), in [0, v_max]
  double omega_ref = 0;  // rotational speed reference (rad/s), in [-omega_max, omega_max]
  bool guarded = false;  // a footprint guard changed the command (cdds controllers only)
};

// The speed limits every controller clips its output to. Paper Section 4: 1 m/s and 1 rad/s.
struct SpeedLimits {
  double v_max = 1.0;      // forward speed limit (m/s); outputs lie in [-v_reverse, v_max]; 1.0
  double omega_max = 1.0;  // rotational speed limit (rad/s); outputs lie in [-omega_max, omega_max]; 1.0
  double v_reverse = 0.0;  // reverse speed limit (m/s); 0 = forward only (default)
};

// `out` with v_ref clipped to [-v_reverse, v_max] and omega_ref to [-omega_max, omega_max]; NaN becomes 0.
ControlOutput clip_to_limits(const ControlOutput& out, const SpeedLimits& limits);

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // Forget any state from a previous run (histories, filters).
  virtual void reset() {}
  virtual ControlOutput act(const ControlInput& in) = 0;
};

}  // namespace cdds::control
