// The footprint guard's settings and what it knows of the chair and the LiDAR: plain,
// immutable structs (MuJoCo's model side), parsed once and shared by every part of the guard
// (footprint_guard.hpp says what the guard does; docs/formats.md, "Footprint guard").
#pragma once

namespace cdds::deploy {

// The horizon (s) a `deploy.guard` section defaults to: one control period, the least that
// keeps a way to stop (docs/training.md, "Sixth pass").
constexpr double kGuardHorizon = 0.1;

// The guard's settings (config `deploy.guard` or `env.guard`, cdds export --guard). Immutable.
struct GuardSpec {
  // s, how long a command is predicted as held before braking, in [0, 10]; 0 = off (default)
  double horizon = 0.0;
  double margin = 0.03;  // m, the clearance kept around the footprint, in [0, 1]; default 0.03
  // m, how far from O remembered scan points are kept, in [0, 20]; 0 = the current scan only;
  // default 2
  double memory = 2.0;
  // s at rest against the user's forward command before backing up, in [0, 10]; 0 = never
  // (default)
  double backup_after = 0.0;
  double backup_distance = 0.3;  // m, how far a back-up goes, in [0, 2]; default 0.3
  // m/s, the back-up's speed, in (0, v_max] (the chair reverses at most chair.v_reverse);
  // default 0.15
  double backup_speed = 0.15;
  // Whether commands must keep the footprint in space known to be free (step 7); default false
  bool seen_only = false;
  // m, with seen_only: the space within this of the footprint at a run's start taken as free,
  // in [0, 2]; default 0.6
  double start_free = 0.6;
  // Control periods, in [0, kMaxScanLatency], by which a scan given to observe() is older than
  // the speeds given with it (the LiDAR's latency): its returns are placed where the chair was
  // then, by odometry. Default 0
  int scan_latency = 0;
  // The odometry's scale error the guard allows for, in [0, 0.5] (0.05: the measured forward
  // and rotational speeds within 5 % of the true ones): a remembered point is kept clear
  // together with the region where such errors may have moved it since a return last
  // confirmed it (docs/formats.md, "Odometry tolerance"). Default 0 (off)
  double odometry_tolerance = 0.0;
};

// The longest scan latency (control periods) a guard compensates.
constexpr int kMaxScanLatency = 10;

// What the guard needs to know of the chair (exported from the config's chair and lidar): its
// footprint and the motor model of sim::ChairSpec, per wheel.
struct ChairModel {
  double length = 1.1;            // m, footprint length (centred on O); default 1.1
  double width = 0.7;             // m, footprint width; default 0.7
  double lidar_x = 0.55;          // m, LiDAR mount ahead of O; default 0.55
  double lidar_y = 0.0;           // m, LiDAR mount left of O; default 0
  double wheel_radius = 0.27;     // m, drive wheel radius R; default 0.27
  double half_track = 0.325;      // m, wheel <-> O distance d; default 0.325
  double motor_tau = 0.15;        // s, first-order lag of each wheel (0 = none); default 0.15
  double wheel_accel_max = 6.0;   // rad/s^2, wheel acceleration limit; default 6
  double wheel_speed_max = 6.0;   // rad/s, wheel speed limit; default 6
  // Motor updates per control period (sim::ChairSpec::substeps), in [1, 1000]: the wheels'
  // speeds change at these instants and hold between them; default 4
  int motor_steps = 4;
};

// The LiDAR and control facts the guard uses (from PolicyMeta).
struct GuardContext {
  int beams = 360;               // beams of a scan
  double fov = 3.14159265358979323846;  // rad, centred ahead; beam 0 on the right
  double range_max = 6.0;        // m; a range at or above it is no return
  // m; a range at or below it is a return closer than this (the scan is clipped to it)
  double range_min = 0.05;
  double control_period = 0.1;   // s, time between two observe() calls
  double v_max = 1.0;            // m/s
  double omega_max = 1.0;        // rad/s
};

}  // namespace cdds::deploy
