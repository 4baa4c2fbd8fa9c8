// The wheelchair and its LiDAR, parsed once from the `chair:` and `lidar:` sections of a config
// and never mutated (parallel simulations share them). Units: metres, seconds, radians.
#pragma once

#include "cdds/io/yaml_reader.hpp"

namespace cdds::sim {

// Differential drive (paper Eqs. 1-2): Omega = (w_R - w_L) R / (2 d), V = (w_R + w_L) R / 2, with
// w_A = right wheel, w_B = left wheel. Point O (the pose) is the footprint's barycenter and lies on
// the drive-wheel axis; d is half the distance between the wheel contact lines.
struct ChairSpec {
  double width = 0.7;          // m, footprint width (Table 1); default 0.7
  double length = 1.1;         // m, footprint length (Table 1); default 1.1
  double wheel_radius = 0.27;  // m, drive wheel radius R (Table 1); default 0.27
  double d = 0.325;            // m, wheel <-> O distance: (0.7 - 0.05 wheel width) / 2; 0.325
  double v_max = 1.0;          // m/s, forward command range [0, v_max] (Sec. 4); default 1
  // m/s, the chair's reverse limit: the simulator takes speed commands in [-v_reverse, v_max].
  // The policy's actions stay in [0, v_max] (Sec. 4); only a footprint guard's back-up
  // (deploy.guard.backup_*) reverses. Default 0.3
  double v_reverse = 0.3;
  double omega_max = 1.0;      // rad/s, turn command range [-omega_max, omega_max]; default 1
  // Motor model, per wheel, applied at every physics sub-step to the wheel speed w toward its
  // reference r: first-order lag w += (r - w) (1 - exp(-dt / tau)), the change limited to
  // accel_max * dt, the speed to [-wheel_speed_max, wheel_speed_max].
  double motor_tau = 0.15;         // s, lag time constant (0 = no lag); default 0.15
  double accel_max = 6.0;          // rad/s^2, wheel acceleration limit; default 6 (1.6 m/s^2)
  double wheel_speed_max = 6.0;    // rad/s, wheel speed limit; default 6 (1.62 m/s rim speed)
  double control_period = 0.1;     // s, one env step; default 0.1
  int substeps = 4;                // physics sub-steps per control period; default 4 (25 ms)
  double density = 80.0;           // kg/m^2, footprint density (mass ~62 kg); default 80
};

// A planar LiDAR at the front of the chair. Beam i (0 = rightmost) points at
// -fov/2 + (i + 0.5) fov / beams from the chair's heading; ranges are clipped to
// [range_min, range_max], range_max when nothing is hit.
struct LidarSpec {
  int beams = 360;            // beam count; default 360
  double fov = M_PI;          // rad, field of view; default pi (180 degrees)
  double range_min = 0.05;    // m, default 0.05
  double range_max = 6.0;     // m, default 6
  double noise_sigma = 0.01;  // m, Gaussian range noise (0 = none); default 0.01
  double mount_x = 0.55;      // m, mount point ahead of O, chair frame; default length/2 = 0.55
  double mount_y = 0.0;       // m, mount point to the left of O; default 0
};

// Reads a `chair:` mapping (absent keys keep the defaults above) and calls r.finish().
ChairSpec parse_chair(io::MapReader& r);
// Reads a `lidar:` mapping and calls r.finish().
LidarSpec parse_lidar(io::MapReader& r);

}  // namespace cdds::sim
