#include "cdds/sim/chair_spec.hpp"

#include <cmath>

namespace cdds::sim {

ChairSpec parse_chair(io::MapReader& r) {
  ChairSpec c;
  c.width = r.get_in<double>("width", c.width, 0.1, 5.0);
  c.length = r.get_in<double>("length", c.length, 0.1, 5.0);
  c.wheel_radius = r.get_in<double>("wheel_radius", c.wheel_radius, 0.01, 2.0);
  c.d = r.get_in<double>("d", c.d, 0.01, 5.0);
  c.v_max = r.get_in<double>("v_max", c.v_max, 0.01, 10.0);
  c.v_reverse = r.get_in<double>("v_reverse", c.v_reverse, 0.0, 10.0);
  c.omega_max = r.get_in<double>("omega_max", c.omega_max, 0.01, 20.0);
  c.motor_tau = r.get_in<double>("motor_tau", c.motor_tau, 0.0, 10.0);
  c.accel_max = r.get_in<double>("accel_max", c.accel_max, 0.01, 1e6);
  c.wheel_speed_max = r.get_in<double>("wheel_speed_max", c.wheel_speed_max, 0.01, 1e3);
  c.control_period = r.get_in<double>("control_period", c.control_period, 1e-3, 10.0);
  c.substeps = r.get_in<int>("substeps", c.substeps, 1, 1000);
  c.density = r.get_in<double>("density", c.density, 0.1, 1e5);
  if (c.d > c.width / 2 + 1e-9) r.fail("d", "the wheels must lie within the footprint (d <= width/2)");
  r.finish();
  return c;
}

LidarSpec parse_lidar(io::MapReader& r) {
  LidarSpec l;
  l.beams = r.get_in<int>("beams", l.beams, 1, 100000);
  l.fov = r.get_in<double>("fov", l.fov, 1e-3, 2 * M_PI);
  l.range_min = r.get_in<double>("range_min", l.range_min, 0.0, 1e3);
  l.range_max = r.get_in<double>("range_max", l.range_max, 1e-3, 1e3);
  if (!(l.range_max > l.range_min)) r.fail("range_max", "must exceed range_min");
  l.noise_sigma = r.get_in<double>("noise_sigma", l.noise_sigma, 0.0, 10.0);
  l.mount_x = r.get_in<double>("mount_x", l.mount_x, -10.0, 10.0);
  l.mount_y = r.get_in<double>("mount_y", l.mount_y, -10.0, 10.0);
  r.finish();
  return l;
}

}  // namespace cdds::sim
