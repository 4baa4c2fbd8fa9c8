// The evaluation's pictures, as SVG documents: the paths of every controller in a scenario (paper
// Fig. A1) and the success rate against door width (paper Fig. 10).
#pragma once

#include <string>
#include <vector>

#include "cdds/eval/runner.hpp"
#include "cdds/eval/summary.hpp"

namespace cdds::eval {

// The scenario's world (obstacles, goal, route, start) and the path of every nominal run of
// scenario `index`, one colour per controller, collisions marked with a red cross. A world with
// random boxes has every run's boxes drawn faintly.
std::string trajectories_svg(const std::vector<Scenario>& scenarios, size_t index,
                             const EvalOptions& options, const std::vector<JobResult>& results);

// Runs of a world with random boxes get a picture of their own (run_svg), since the scenario's
// picture cannot show which boxes a path met: the runs of scenario `index` in which some
// controller collided, in order, at most kMaxRunPictures of them. Empty for other worlds.
constexpr size_t kMaxRunPictures = 20;
std::vector<int> pictured_runs(const std::vector<Scenario>& scenarios, size_t index,
                               const EvalOptions& options, const std::vector<JobResult>& results);

// Nominal run `run` of scenario `index`: the world with that run's random boxes and every
// controller's path in it, the legend naming each controller's outcome.
std::string run_svg(const std::vector<Scenario>& scenarios, size_t index, int run,
                    const EvalOptions& options, const std::vector<JobResult>& results);

// A world with people: the runs pictured with their people (people_run_svg), run 0 and then the
// runs in which some controller collided, at most kMaxRunPictures in all. Empty without people.
std::vector<int> people_pictured_runs(const std::vector<Scenario>& scenarios, size_t index,
                                      const EvalOptions& options,
                                      const std::vector<JobResult>& results);

// Nominal run `run` of scenario `index` with controller `controller`: the chair's path and every
// person's, darker as time goes on, with a dot and its time (s) every kTimeMark seconds on each,
// so that a reader sees who was where when; contacts people caused are marked by a ring.
constexpr double kTimeMark = 2.0;  // s
std::string people_run_svg(const std::vector<Scenario>& scenarios, size_t index, int run,
                           size_t controller, const EvalOptions& options,
                           const std::vector<JobResult>& results);

// One panel per swept scenario: success rate (%) against door width (m), a line per controller.
// Empty if `points` is empty.
std::string doors_svg(const std::vector<Scenario>& scenarios, const EvalOptions& options,
                      const std::vector<DoorPoint>& points);

}  // namespace cdds::eval
