// A safety guard on the final speed command. It remembers the LiDAR's points (moved by
// odometry from the measured speeds, so that a door jamb beside or behind the chair, out of the
// 180-degree view, is still known), predicts the footprint's motion under a command, and
// replaces a command that would bring the footprint closer than a margin to a point by the
// nearest one that does not. Part of the exported policy (meta/guard_*), so that cdds_policy and
// `cdds eval` apply the very same guard; docs/formats.md, "Footprint guard".
//
// Per step (FootprintGuard::observe, then FootprintGuard::apply):
//  1. Odometry: the pose moves over one control period as the wheels went from the previous
//     measured speeds toward the last command apply() let through, under the motor model
//     (ChairModel, motor_steps updates per period), corrected linearly in time so that they
//     end at the speeds measured now (before the first command: the mean of the two measured
//     speeds). Between two motor updates the chair moves as the simulator moves it: straight
//     along the heading it had, while the heading turns at the constant rate.
//  2. The scan's returns (ranges below range_max; the minimum of each group of beams spanning
//     at most 1 degree) join the remembered points, in the odometry frame (at the pose of
//     scan_latency calls before, where the LiDAR took the scan); two neighbouring
//     returns less than 15 cm apart are one surface, filled in every centimetre. A return at
//     range_min is something at most that close: it is placed 1 mm outside the footprint
//     along its beam, not at range_min. A remembered point
//     is forgotten once it is more than `memory` metres from O, or when this scan sees
//     through it (it lies in the field of view and the beam toward it returns from 5 cm or
//     more beyond it). No return (range_max or +inf) and no data (NaN) see through nothing:
//     a missed return on a jamb (glass, black, glancing, a dropout) reads the same as an
//     open door, so it must not erase the jamb (docs/formats.md, "Missing returns"). One
//     point is kept per 1 cm cell, the newest. So what has left the view stays known however
//     long the chair stands or turns on the spot, and what has moved away is cleared once a
//     return from beyond it is seen.
//  3. The points within reach (the footprint's half diagonal + the farthest the prediction can
//     take O + margin) are moved into the current chair frame.
//  4. A command (v, omega) is predicted as held for `horizon` seconds and then braked to a stop
//     (command (0, 0)): each wheel's speed approaches its reference as the simulator's motors
//     do (first-order lag, acceleration and speed limits, motor_steps updates per period),
//     starting from the measured speeds; the footprint is sampled between the updates.
//     Its clearance is the least distance of a point to the footprint (a rectangle centred on
//     O) along the way. A command that passes leaves a way to stop, so the next step has one.
//  5. With c0 the clearance at rest now, the command is kept if its clearance is at least
//     min(margin, max(c0 / 2, min(c0, 1 cm))): the margin, or inside it half of what there
//     is, never below 1 cm (or below c0 if closer still). Otherwise the guard takes the first
//     of a grid of candidates (v' in {1, 3/4, 1/2, 1/4, 0} x v; omega' the command's or one
//     of 11 values in [-omega_max, omega_max]), in order of their distance
//     ((v' - v) / v_max)^2 + ((omega' - omega) / omega_max)^2, that keeps that clearance, and
//     stops (0, 0) when none does.
//  6. Back-up (off unless backup_after > 0): when the chair has stood at rest for
//     backup_after seconds, sent no forward command, while the user asks to go forward (a
//     front corner against a jamb, off the door's axis: no forward command nor turn on the
//     spot frees it, and the chair has no reverse of its own), it backs up at backup_speed for
//     backup_distance, turning as the user steers. The LiDAR does not look back: it backs up
//     no farther than it has come beyond its own length (the net distance odometry has driven
//     forward since clear(), never below 0, less the footprint's length: what the footprint
//     covers and backs into was ahead of the LiDAR then, if it drove straight). Each step is
//     predicted and checked against the remembered points like any command (steered, else
//     straight), and the back-up ends early when neither keeps the clearance or when the
//     user stops asking to go forward.
//  7. Seen space (off unless seen_only): the remembered points are only what the LiDAR has
//     hit, and a box's face it never looked at is not among them. With seen_only, the guard
//     also keeps a grid of space known to be free (FreeSpace, 4 cm cells): where the footprint
//     has been since clear(), where a beam has gone through to its return within 2 m of the
//     LiDAR (a beam without a return marks nothing), and, at a
//     run's start, the `start_free` metres around the footprint (the chair starts where it
//     can move). A command passes only if, along its prediction, the footprint's edge stays in
//     that space wherever it is behind the LiDAR and more than 1 mm outside where the
//     footprint stands: a turn that swings the rear or a side into an unseen corner does not
//     pass. Each back-up step is checked the same way, along the whole edge.
// Everything is allocated at construction; observe and apply allocate nothing.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cdds/deploy/free_space.hpp"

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

class FootprintGuard {
 public:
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

  FootprintGuard() = default;  // off
  FootprintGuard(const GuardSpec& spec, const ChairModel& chair, const GuardContext& context);

  bool enabled() const { return spec_.horizon > 0; }
  // A new run: forgets the odometry, the points and the speeds (not set_scan_age's age).
  void clear();
  // The age (s) of the scans the next observe() calls get, as a ROS node knows it from their
  // stamps, in place of spec.scan_latency: their returns are placed where odometry had the
  // chair then, between the poses of two observe() calls (at most kMaxScanLatency periods
  // back; an older age counts as that). A negative or non-finite age restores scan_latency.
  void set_scan_age(double seconds);
  // This step's scan (`beams` ranges, m) and measured speeds (m/s, rad/s).
  void observe(const float* ranges, double v_chair, double omega_chair);
  // Replaces (*v, *omega) (m/s, rad/s) by the guarded command; returns true if it changed it.
  // The result is the command the next observe() takes the chair to have followed: call
  // observe, then apply, once per control period, and send the chair what apply returns.
  // The user's command (v_user, omega_user; m/s, rad/s) starts and steers a back-up (step 6);
  // it is not used otherwise (the default, no user, never backs up).
  bool apply(double* v, double* omega, double v_user = 0.0, double omega_user = 0.0);
  // The chair was sent (v, omega) (m/s, rad/s) instead of what the last apply() returned:
  // the next observe() takes that as the command followed. No effect before the first apply().
  void sent(double v, double omega) {
    if (!has_command_) return;
    command_v_ = v;
    command_omega_ = omega;
  }
  // Whether the last apply() sent the chair backing up.
  bool backing_up() const { return backed_up_; }

  // The least distance (m) of a remembered point to the footprint while the chair follows (v,
  // omega) for the horizon and then brakes; +inf without points. With a `floor` > 0 it skips the
  // points that cannot come that close and stops once below it: the result is then exact only
  // below the floor, and otherwise some value at or above it.
  double predicted_clearance(double v, double omega, double floor = -1) const;
  // The same at rest, now.
  double clearance_now() const;
  // Points within reach (remembered or in this scan), in the current chair frame.
  int points() const { return static_cast<int>(work_x_.size()); }
  // Points remembered, within `memory` of O.
  int remembered() const { return static_cast<int>(map_x_.size()); }
  // Remembered point i (< remembered()) in the current chair frame (m ahead, m left of O).
  void remembered_point(int i, double* x, double* y) const {
    const double dx = map_x_[i] - x_, dy = map_y_[i] - y_;
    const double c = std::cos(theta_), s = std::sin(theta_);
    *x = c * dx + s * dy;
    *y = -s * dx + c * dy;
  }
  // Whether the point (x ahead, y left of O, m, in the current chair frame) is known free
  // (step 7); always false without seen_only.
  bool known_free(double x, double y) const;
  // The odometry pose (m, m, rad) in the frame of the run's first observe().
  double odom_x() const { return x_; }
  double odom_y() const { return y_; }
  double odom_theta() const { return theta_; }

 private:
  // Squared distance (m^2) of a point (x ahead, y left of O, in the footprint's frame) to the
  // footprint, 0 inside.
  // Whether (x, y) (m, chair frame) lies strictly inside the footprint.
  bool inside(double x, double y) const {
    return std::abs(x) < chair_.length / 2 && std::abs(y) < chair_.width / 2;
  }
  double outside2(double x, double y) const {
    const double ex = std::max(std::abs(x) - chair_.length / 2, 0.0);
    const double ey = std::max(std::abs(y) - chair_.width / 2, 0.0);
    return ex * ex + ey * ey;
  }
  // Fills path_x_, path_y_, path_th_ with the footprint's poses under (v, omega) (held, then
  // braking); returns how many. Their cosines and sines follow on demand (trig()).
  int predict(double v, double omega) const;
  // Makes path_c_, path_s_ valid for the first n poses of the last predict().
  void trig(int n) const;
  // The bounding box (m, current chair frame) of O at poses k0 to k1 - 1 of the last predict().
  void path_box(int k0, int k1, double* lo_x, double* hi_x, double* lo_y, double* hi_y) const;

  // apply()'s choice, without remembering it.
  bool choose(double* v, double* omega) const;
  // The clearance (m) a command must keep now (step 5).
  double needed_clearance() const;
  // Step 6: the back-up command (*v, *omega) for this step if one is under way and a steered
  // or straight one keeps the clearance; false (and the back-up over) otherwise.
  bool back_up(double omega_user, double* v, double* omega);
  // Whether (v, omega) keeps the clearance `need` (m) and, with seen_only, the footprint's
  // edge behind x_limit (m, current chair frame) in known free space (step 7); one prediction.
  bool passes(double v, double omega, double need, double x_limit) const;
  // predicted_clearance() along the n poses predict() left. With a floor it goes along the
  // path in chunks of poses and stops in the first that comes below it.
  double clearance_along(int n, double floor) const;
  // Whether the footprint's edge along the n poses predict() left stays in known free
  // space where it is behind x_limit (m, current chair frame) and more than kKnownSkip outside
  // the footprint where it stands (step 7).
  bool path_known_free(int n, double x_limit) const;
  // Marks a beam's ray as free (step 7): from the LiDAR, along the bearing of cosine and sine
  // (bc, bs) (from the LiDAR's axis), to `range` (m) or kSeenRange, whichever is nearer, from
  // the odometry pose (x, y) (m) of heading cosine and sine (c, s).
  void mark_ray(double x, double y, double c, double s, double bc, double bs, double range);
  // The range (m) at which a return clipped to range_min is kept along a beam of this bearing
  // (rad, from the LiDAR): the first point kTooClose outside the footprint, at most range_min.
  double too_close(double bearing) const;
  // Moves the odometry pose over the last control period to the measured speeds (v, omega).
  void advance(double v, double omega);
  // With an odometry tolerance: the pose's sensitivities after a step from (x0, y0, th0).
  void sensitivity_step(double x0, double y0, double th0);
  // Adds an odometry-frame point to next_ unless its 1 cm cell has one already this step
  // (`always`: whatever the cell holds, and without claiming it). With an odometry tolerance,
  // (svx, svy, swx, swy) is the point's sensitivity to the odometry's scale errors (below).
  bool keep(double x, double y, bool always = false);
  void keep_sens(double svx, double svy, double swx, double swy);
  // Whether the n poses predict() left keep every point's clearance: the point's own
  // uncertainty (work_u_) plus `need`, or less for a point already nearer (odometry tolerance).
  bool uncertain_passes(int n, double need) const;
  // Whether this scan's groups g and g + 1 both returned, less than kJoin apart (one surface).
  bool joined(int g) const;
  // Whether groups g and g + 1 (joined) straddle a convex corner pointing at the LiDAR: the
  // face through groups g - 1 and g meets the face through g + 1 and g + 2 between the two
  // beams, nearer the LiDAR than their chord; (*cx, *cy) is that corner, chair frame (m).
  bool corner(int g, double* cx, double* cy) const;

  GuardSpec spec_;
  ChairModel chair_;
  GuardContext ctx_;
  MotorStep motor_;
  int stride_ = 1;                      // beams per stored point
  double reach_ = 0;                    // m, points farther from O than this are ignored
  std::vector<double> map_x_, map_y_;   // remembered points, odometry frame (kMaxPoints)
  std::vector<double> next_x_, next_y_;  // the map being built this step
  struct Slot {
    uint64_t key = 0;    // the 1 cm cell it holds
    uint64_t stamp = 0;  // the observe() call that wrote it (older: free)
  };
  std::vector<Slot> table_;  // the 1 cm de-duplication's hash table (open addressing)
  uint64_t stamp_ = 0;
  std::vector<float> work_x_, work_y_;  // points within reach, current chair frame
  // Odometry tolerance kappa (m per m driven, rad per rad turned; 0: off): the pose's
  // sensitivity to a scale error of the measured forward speed (sv: dx, dy, dtheta) and of the
  // rotational speed (sw), each remembered point's (map_s_: svx, svy, swx, swy per point), and
  // each point within reach's uncertainty (m, work_u_) and clearance now (m, work_now_).
  double odom_tol_ = 0;
  double sv_x_ = 0, sv_y_ = 0, sv_th_ = 0, sw_x_ = 0, sw_y_ = 0, sw_th_ = 0;
  std::vector<double> map_s_, next_s_;
  std::vector<float> unc_x_, unc_y_, work_u_, work_now_;  // the sub-points, chair frame
  mutable std::vector<float> work_t_;  // uncertain_passes()' thresholds
  std::vector<double> group_x_, group_y_;  // this scan's return of each beam group, chair frame
  std::vector<char> group_ok_;             // whether the group returned
  // Prediction scratch (kMaxSamples each): the poses in the current chair frame (m, m, rad),
  // and the cosine and sine of the first trig_ready_ headings.
  mutable std::vector<double> path_x_, path_y_, path_th_, path_c_, path_s_;
  mutable int trig_ready_ = 0;
  std::vector<double> beam_c_, beam_s_;  // cosine and sine of each beam's bearing
  double x_ = 0, y_ = 0, theta_ = 0;    // odometry pose
  bool has_speeds_ = false;
  double v_ = 0, omega_ = 0;            // the last measured speeds
  bool has_command_ = false;
  double command_v_ = 0, command_omega_ = 0;  // the last command apply() let through
  int blocked_ = 0;      // consecutive apply() calls that held the chair at rest (step 6)
  int backup_left_ = 0;  // control periods of the back-up under way still to go
  bool backed_up_ = false;  // the last apply() sent a back-up command
  double driven_ = 0;       // m, net distance driven forward since clear(), at least 0
  FreeSpace free_;          // known free space, odometry frame (only with seen_only)
  // The odometry poses of the last kPoseHistory observe() calls (a ring; step 2's latency).
  static constexpr int kPoseHistory = kMaxScanLatency + 1;
  std::array<double, kPoseHistory> hist_x_{}, hist_y_{}, hist_theta_{};
  int hist_head_ = 0, hist_count_ = 0;
  double scan_age_ = -1;  // s, set_scan_age()'s; -1: spec_.scan_latency periods
  std::vector<double> outline_x_, outline_y_;  // m, points along the footprint's edge
  // path_known_free's scratch: per edge point, the free-space cell last found known free.
  mutable std::vector<int64_t> seen_i_, seen_j_;
};

}  // namespace cdds::deploy
