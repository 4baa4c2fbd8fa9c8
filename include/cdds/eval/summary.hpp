// Aggregates of the evaluation's runs: one Summary per scenario x controller (the scenario as
// written, the rows of the paper's Table 2) and one DoorPoint per door scenario x controller x
// width (the points of the paper's Fig. 10).
#pragma once

#include <string>
#include <vector>

#include "cdds/eval/runner.hpp"

namespace cdds::eval {

struct Summary {
  size_t scenario = 0;
  size_t controller = 0;
  int runs = 0;
  double avg_speed = 0;       // mean over runs of the average forward speed (m/s)
  MeanStd jerkiness;          // pooled over every step of every run (rad/s^2)
  int collisions = 0;         // runs that ended in a collision
  int successes = 0;          // runs that reached the goal
  double time_to_goal = 0;    // mean over successful runs (s); NaN if none
  double dev_v = 0;           // mean over runs of mean |V_ref - V_user| (m/s)
  double dev_omega = 0;       // mean over runs of mean |Omega_ref - Omega_user| (rad/s)
  double dev_v_clear = 0;     // the same over steps with no obstacle near (m/s); NaN if none
  double dev_omega_clear = 0;  // (rad/s); NaN if none
  // Among people (RunMetrics):
  int chair_caused = 0;         // runs that ended at a chair-caused contact with a person
  int person_caused = 0;        // contacts people caused, over all runs
  double min_person_distance = 0;  // m, mean over runs of each run's least distance; NaN: none
  double intimate_share = 0;    // mean over runs
  double personal_share = 0;    // mean over runs
  double time_frozen = 0;       // s, mean over runs
  double walking_lost = 0;      // m, mean over runs
};

struct DoorPoint {
  size_t scenario = 0;
  size_t controller = 0;
  double width = 0;  // m
  int runs = 0;
  int successes = 0;
  int collisions = 0;
  double success_rate() const { return runs ? double(successes) / runs : 0.0; }
};

// Summaries of the nominal runs, in scenario then controller order.
std::vector<Summary> summarise(const std::vector<JobResult>& results, size_t scenarios,
                               size_t controllers);

// Sweep points, in scenario, controller, width order.
std::vector<DoorPoint> door_points(const std::vector<JobResult>& results);

}  // namespace cdds::eval
