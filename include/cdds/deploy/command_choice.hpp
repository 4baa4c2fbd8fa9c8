// The footprint guard's choice of command, apart from whether a command passes (which needs the
// prediction and the clearance): step 5's grid of candidates, in the order the guard tries them
// when the command itself does not pass, and step 6's back-up timer (when the chair has stood
// at rest against the user's forward command long enough, how many periods to back up).
#pragma once

#include <array>
#include <cstddef>

#include "cdds/deploy/guard_spec.hpp"

namespace cdds::deploy {

// A candidate command: its distance to the command asked for (dimensionless, below), the
// command (m/s, rad/s), and its place in the grid (ties keep the grid's order).
struct CommandCandidate {
  double cost = 0, v = 0, omega = 0;
  int order = 0;
};

// The grid: v' in {1, 3/4, 1/2, 1/4, 0} x v, omega' the command's or one of 11 values in
// [-omega_max, omega_max], but the command itself.
constexpr size_t kMaxCandidates = 5 * 12;
using CommandCandidates = std::array<CommandCandidate, kMaxCandidates>;

// Fills `out` with the grid's candidates for the command (v m/s, omega rad/s), nearest first
// by ((v' - v) / v_max)^2 + ((omega' - omega) / omega_max)^2 (v_max m/s, omega_max rad/s);
// returns how many (a stop's scales are one: only its turns).
size_t command_candidates(double v, double omega, double v_max, double omega_max,
                          CommandCandidates* out);

// Step 6's timer and distance. Per apply(): start(v_user) (whether the user asks to go
// forward; a back-up under way ends when not), due() (a back-up step is to be tried), then
// stepped() or stop(), and last count() with what the guard sent.
class BackUp {
 public:
  BackUp() = default;
  // `footprint_length`: m; `control_period`: s; `v_max`: m/s.
  BackUp(const GuardSpec& spec, double footprint_length, double control_period, double v_max);

  void clear() { blocked_ = left_ = 0; }
  // The user's forward command this period (m/s): above 5 % of v_max asks to go forward.
  void start(double v_user);
  bool forward() const { return forward_; }
  bool due() const { return left_ > 0; }
  void stepped() { --left_; }  // one back-up step sent
  void stop() { left_ = 0; }   // no back-up step passes: the back-up is over
  // After the choice: the measured speed (m/s), the forward speed sent (m/s), whether it was a
  // back-up step, and the net distance driven forward since clear() (m). Counts the periods
  // held at rest while the user asks to go forward; at backup_after it starts a back-up of
  // backup_distance, no farther than driven less the footprint's length (what the footprint
  // covers then was ahead of the LiDAR once), at backup_speed.
  void count(double v_measured, double v_sent, bool backed_up, double driven);
  int left() const { return left_; }  // control periods of the back-up still to go

 private:
  double after_ = 0, distance_ = 0, speed_ = 0;  // s, m, m/s (GuardSpec's backup_*)
  double length_ = 0;   // m
  double period_ = 0;   // s
  double v_max_ = 0;    // m/s
  bool forward_ = false;
  int blocked_ = 0;  // consecutive periods held at rest
  int left_ = 0;     // control periods of the back-up under way still to go
};

}  // namespace cdds::deploy
