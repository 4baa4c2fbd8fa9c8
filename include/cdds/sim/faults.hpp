// Sensor faults of the simulated LiDAR and odometry (issue 23), parsed once from a `faults:`
// mapping (a fault file's, or a config's env.faults) and never mutated. Every fault is off by
// default, and with all of them off the simulator draws nothing more and its results are
// byte-identical to a build without faults. The simulator keeps the true scan and speeds
// (Simulation::scan, v, omega) and gives a controller the measured ones (measured_scan,
// measured_v, measured_omega). docs/formats.md, "Fault file", has the schema and the models.
// The user's faults (tremor, a hand that lets go) belong to the simulated user: eval::Driver.
#pragma once

#include "cdds/io/yaml_reader.hpp"

namespace cdds::sim {

// What the LiDAR gets wrong. A beam with no return reads range_max (what the simulator's LiDAR
// reads when nothing is within range); dust reads range_min.
struct LidarFaults {
  double dropout = 0;      // probability, [0, 1], that a beam returns nothing, each on its own; 0
  // Bursts: blind sectors of `burst_beams` adjacent beams that return nothing. A burst starts
  // at each beam with probability burst_share / burst_beams, so that about burst_share of the
  // scan is blind (less where bursts overlap).
  double burst_share = 0;  // [0, 1), expected share of the beams inside bursts; default 0 (none)
  int burst_beams = 20;    // beams per burst, [1, 10000]; default 20
  // rad, (0, pi/2]: no return where the beam meets the surface farther than this from its
  // normal (glancing incidence); 0 = off (default)
  double incidence_max = 0;
  // Probability, [0, 1], that each box (a world's `boxes` and random boxes) is glass this run,
  // drawn at reset: glass returns nothing and the beam goes on to what is behind it (as a
  // `surface: glass` in the world file does). Default 0
  double glass_boxes = 0;
  // rad, [0, pi/2): glass (these boxes and `surface: glass`) returns a beam that meets it
  // within this of its normal, as real glass reflects a LiDAR's pulse back near normal
  // incidence; 0 = glass never returns (default)
  double glass_return = 0;
  double spurious = 0;  // probability, [0, 1], that a beam reads range_min (dust); default 0
  // Control periods, [0, 100], by which the scan a controller gets is old; default 0
  int latency = 0;
  // Probability, [0, 1], that a scan is lost: the controller gets the previous one again; 0
  double scan_drop = 0;
  // What the scan's stamp says (Simulation::measured_scan_stamp_age): false, the time the LiDAR
  // took it (a ROS driver's header.stamp; default), so that a controller that reads stamps knows
  // a late or repeated scan's age; true, the time it arrived, as a driver that stamps on receipt
  // does: every scan then looks new.
  bool stamp_on_arrival = false;

  // Whether anything above changes the scan.
  bool any() const {
    return dropout > 0 || burst_share > 0 || incidence_max > 0 || glass_boxes > 0 ||
           glass_return > 0 || spurious > 0 || latency > 0 || scan_drop > 0;
  }
};

// What odometry gets wrong: measured = (1 + scale) true + bias, and in a control period that
// slips (probability slip), measured = (1 + slip_error) (1 + scale) true + bias (the wheels turn
// more than the chair moves).
struct OdometryFaults {
  double scale_v = 0;      // relative error of the forward speed, [-0.9, 0.9]; default 0
  double scale_omega = 0;  // relative error of the rotational speed, [-0.9, 0.9]; default 0
  double bias_v = 0;       // m/s, [-1, 1]; default 0
  double bias_omega = 0;   // rad/s, [-1, 1]; default 0
  double slip = 0;         // probability, [0, 1], that a control period slips; default 0
  double slip_error = 0.5;  // relative over-reading in a slip, [-1, 10]; default 0.5

  bool any() const {
    return scale_v != 0 || scale_omega != 0 || bias_v != 0 || bias_omega != 0 || slip > 0;
  }
};

struct FaultSpec {
  LidarFaults lidar;
  OdometryFaults odometry;
  bool any() const { return lidar.any() || odometry.any(); }
};

// Reads the `lidar:` and `odometry:` mappings of a `faults:` mapping (absent: no fault) and
// checks their ranges; errors name file:line: key. A `user:` key is left to the caller (the
// evaluation's driver reads it); the caller calls r.finish().
FaultSpec parse_faults(io::MapReader& r);

}  // namespace cdds::sim
