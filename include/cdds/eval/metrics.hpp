// Metrics of one evaluation run (paper Section 4), pure functions of its recorded steps.
//
// Jerkiness (paper Eq. 9). Our reading of
//     J = 1/(2N) (sum_i (l_{i+1} - l_i)/(t_{i+1} - t_i) + sum_i (r_{i+1} - r_i)/(t_{i+1} - t_i))
// is the mean, over both wheels and every pair of consecutive control steps, of the ABSOLUTE rate
// of change of the wheel command, |l_{i+1} - l_i| / dt and |r_{i+1} - r_i| / dt: taken literally
// (signed), the sums telescope to (l_T - l_0)/dt and say nothing about smoothness, and the paper's
// "mean and standard deviation of the gradient" (8.3 +- 58.8) only makes sense for magnitudes.
// Its std is the population standard deviation of those 2(N-1) values. The wheel commands are the
// simulator's wheel speed references (rad/s of the drive wheels), so J is in rad/s^2.
//
// User-intent deviation: mean |V_ref - V_user| and |Omega_ref - Omega_user| between what the
// controller sends to the motors and what the joystick asked, over all steps, and over the steps
// where no obstacle is within `clear_distance` (1.5 m) of the chair's footprint, where an ideal
// assistant should not interfere at all.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "cdds/sim/geometry.hpp"

namespace cdds::eval {

// One control period of a run, as recorded by the runner (values at the start of the period,
// commands decided in it).
struct StepRecord {
  double t = 0;            // simulated time (s)
  double x = 0, y = 0;     // chair position, point O (m)
  double theta = 0;        // heading (rad)
  double v = 0;            // measured forward speed (m/s)
  double omega = 0;        // measured rotational speed (rad/s)
  double v_user = 0;       // joystick forward command (m/s)
  double omega_user = 0;   // joystick rotational command (rad/s)
  double v_ref = 0;        // controller's forward reference (m/s)
  double omega_ref = 0;    // controller's rotational reference (rad/s)
  double wheel_left = 0;   // left wheel command (rad/s)
  double wheel_right = 0;  // right wheel command (rad/s)
  double nearest = 0;      // distance from the footprint to the nearest obstacle (m)
  double nearest_person = std::numeric_limits<double>::infinity();  // ... to a person (m)
  bool guarded = false;    // the controller's footprint guard changed its command
};

// Where a person was at the start of a control period (for the trajectory pictures).
struct PersonSample {
  float t = 0;     // s
  int id = 0;      // the person (cdds/sim/crowd.hpp, PersonState::id)
  float x = 0;     // m
  float y = 0;     // m
};

enum class Outcome {
  kGoal,       // reached the goal without collision within the time limit
  kCollision,  // touched a wall or obstacle
  kTimeout,    // neither, when the time limit ran out
};

// "goal", "collision" or "timeout", as written in results.csv.
std::string outcome_name(Outcome o);

struct RunRecord {
  std::vector<StepRecord> steps;
  double dt = 0.1;            // control period (s)
  Outcome outcome = Outcome::kTimeout;
  double end_time = 0;        // simulated time at the end of the run (s)
  double collision_x = 0;     // where the chair was when it collided (m); valid for kCollision
  double collision_y = 0;
  std::vector<sim::Rect> random_boxes;  // the run's random boxes, as placed at its reset (m)
  // With people in the world:
  bool people = false;            // the world has people
  bool person_collision = false;  // the collision was chair-caused, with a person
  int person_caused = 0;          // contacts people caused (they walked into the chair)
  double walking_lost = 0;        // m, the people's walking lost (sim::Crowd::walking_lost)
  std::vector<PersonSample> people_path;  // every person at every step
};

struct MeanStd {
  double mean = 0;
  double std = 0;
  size_t count = 0;  // number of values behind mean and std
};

struct RunMetrics {
  double avg_speed = 0;      // mean measured forward speed over the run (m/s)
  MeanStd jerkiness;         // Eq. 9, see above (rad/s^2)
  int collisions = 0;        // 0 or 1: a run ends at its first collision
  bool success = false;      // outcome == kGoal
  double time_to_goal = 0;   // (s); NaN unless success
  double path_length = 0;    // distance travelled by point O (m)
  double dev_v = 0;          // mean |V_ref - V_user| over all steps (m/s)
  double dev_omega = 0;      // mean |Omega_ref - Omega_user| over all steps (rad/s)
  double dev_v_clear = 0;    // same over steps with nearest > clear_distance; NaN if none (m/s)
  double dev_omega_clear = 0;  // (rad/s); NaN if none
  size_t clear_steps = 0;    // number of such steps
  size_t guarded_steps = 0;  // steps whose command the footprint guard changed
  // Among people (docs/evaluation.md, "People"); meaningful when the run's world has people.
  int chair_caused = 0;          // 0 or 1: the run ended at a chair-caused contact with a person
  int person_caused = 0;         // contacts people caused
  double min_person_distance = 0;  // m, least footprint-to-body distance over the run (inf: none)
  double intimate_share = 0;     // share of steps with a person within intimate_distance
  double personal_share = 0;     // share of steps with a person within personal_distance
  double time_frozen = 0;        // s, at rest while the user asks to move (kFrozenSpeed)
  double walking_lost = 0;       // m, the people's walking lost
};

// Proxemics (Hall's zones, as CrowdNav and the social navigation metrics use them): a person
// within intimate_distance of the footprint is in the user's intimate space, within
// personal_distance in their personal space.
constexpr double kIntimateDistance = 0.45;  // m
constexpr double kPersonalDistance = 1.2;   // m
// The chair counts as frozen at speeds below kFrozenSpeed and kFrozenTurn while the user's
// forward command is above kPushingSpeed or their rotational one above kPushingTurn.
constexpr double kFrozenSpeed = 0.05;  // m/s
constexpr double kFrozenTurn = 0.1;    // rad/s
constexpr double kPushingSpeed = 0.1;  // m/s
constexpr double kPushingTurn = 0.2;   // rad/s

// Mean and population std of |a_{i+1} - a_i| / (t_{i+1} - t_i) and |b_{i+1} - b_i| / (...)
// together (2(N-1) values). The three vectors have the same length N; fewer than two steps give
// a count of zero and mean = std = 0.
MeanStd jerkiness(const std::vector<double>& left, const std::vector<double>& right,
                  const std::vector<double>& t);

// Mean and std of several MeanStd as if all their values were pooled.
MeanStd pool(const std::vector<MeanStd>& parts);

double average_forward_speed(const RunRecord& run);

RunMetrics compute_metrics(const RunRecord& run, double clear_distance = 1.5);

}  // namespace cdds::eval
