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
// Each step is a part of its own, which the guard composes (docs/formats.md, "Footprint guard"):
// GuardOdometry (step 1), ScanReturns and PointMemory (2), Clearance (3, 5), PredictedPath (4),
// command_candidates and BackUp (5, 6), SeenSpace on a FreeSpace grid (7); their settings are
// guard_spec.hpp's, the footprint's geometry footprint.hpp's, the motor model motor_model.hpp's.
// Everything is allocated at construction; observe and apply allocate nothing.
#pragma once

#include <cmath>

#include "cdds/deploy/clearance.hpp"
#include "cdds/deploy/command_choice.hpp"
#include "cdds/deploy/footprint.hpp"
#include "cdds/deploy/guard_odometry.hpp"
#include "cdds/deploy/guard_spec.hpp"
#include "cdds/deploy/motor_model.hpp"
#include "cdds/deploy/point_memory.hpp"
#include "cdds/deploy/predicted_path.hpp"
#include "cdds/deploy/scan_returns.hpp"
#include "cdds/deploy/seen_space.hpp"

namespace cdds::deploy {

class FootprintGuard {
 public:
  using MotorStep = deploy::MotorStep;  // motor_model.hpp (was a member type)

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
  void sent(double v, double omega) { odom_.sent(v, omega); }
  // Whether the last apply() sent the chair backing up.
  bool backing_up() const { return backed_up_; }

  // The least distance (m) of a remembered point to the footprint while the chair follows (v,
  // omega) for the horizon and then brakes; +inf without points. With a `floor` > 0 it skips the
  // points that cannot come that close and stops once below it: the result is then exact only
  // below the floor, and otherwise some value at or above it.
  double predicted_clearance(double v, double omega, double floor = -1) const;
  // The same at rest, now.
  double clearance_now() const { return near_.now(); }
  // Points within reach (remembered or in this scan), in the current chair frame.
  int points() const { return near_.points(); }
  // Points remembered, within `memory` of O.
  int remembered() const { return static_cast<int>(memory_.size()); }
  // Remembered point i (< remembered()) in the current chair frame (m ahead, m left of O).
  void remembered_point(int i, double* x, double* y) const {
    const OdomPose& p = odom_.pose();
    const size_t k = static_cast<size_t>(i);
    const double dx = memory_.x(k) - p.x, dy = memory_.y(k) - p.y;
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    *x = c * dx + s * dy;
    *y = -s * dx + c * dy;
  }
  // Whether the point (x ahead, y left of O, m, in the current chair frame) is known free
  // (step 7); always false without seen_only.
  bool known_free(double x, double y) const {
    return spec_.seen_only && seen_.known_free(odom_.pose(), x, y);
  }
  // The odometry pose (m, m, rad) in the frame of the run's first observe().
  double odom_x() const { return odom_.pose().x; }
  double odom_y() const { return odom_.pose().y; }
  double odom_theta() const { return odom_.pose().theta; }

 private:
  // observe()'s phases.
  // Where the chair was when the LiDAR took this scan (step 2's latency).
  OdomPose scan_pose() const;
  // Step 7: the footprint (at a run's start grown by start_free) and the scan's rays are free.
  void mark_seen(bool starting, const OdomPose& scan);

  // apply()'s choice, without remembering it (step 5).
  bool choose(double* v, double* omega) const;
  // Step 6: the back-up command (*v, *omega) for this step if a steered or straight one keeps
  // the clearance; false (and the back-up over) otherwise.
  bool back_up(double omega_user, double* v, double* omega);
  // The clearance (m) a command must keep now (step 5).
  double needed_clearance() const { return clearance_to_keep(near_.now(), spec_.margin); }
  // Whether (v, omega) keeps the clearance `need` (m) and, with seen_only, the footprint's
  // edge behind x_limit (m, current chair frame) in known free space (step 7); one prediction.
  bool passes(double v, double omega, double need, double x_limit) const;

  GuardSpec spec_;
  ChairModel chair_;
  GuardContext ctx_;
  GuardOdometry odom_;           // step 1
  ScanReturns returns_;          // step 2: this scan's
  PointMemory memory_;           // step 2: remembered, odometry frame
  Clearance near_;               // steps 3 and 5: the points within reach, chair frame
  mutable PredictedPath path_;   // step 4: the last prediction (scratch)
  BackUp backup_;                // step 6
  bool backed_up_ = false;       // the last apply() sent a back-up command
  SeenSpace seen_;               // step 7 (only with seen_only)
  double scan_age_ = -1;  // s, set_scan_age()'s; -1: spec_.scan_latency periods
};

}  // namespace cdds::deploy
