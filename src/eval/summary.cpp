#include "cdds/eval/summary.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace cdds::eval {

namespace {

// Mean of the finite values; NaN if there is none.
struct FiniteMean {
  double sum = 0;
  int n = 0;
  void add(double v) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  double value() const { return n ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
};

}  // namespace

std::vector<Summary> summarise(const std::vector<JobResult>& results, size_t scenarios,
                               size_t controllers) {
  struct Acc {
    int runs = 0, collisions = 0, successes = 0, chair_caused = 0, person_caused = 0;
    FiniteMean speed, ttg, dv, dw, dv_clear, dw_clear;
    FiniteMean min_person, intimate, personal, frozen, lost;
    std::vector<MeanStd> jerk;
  };
  std::vector<Acc> acc(scenarios * controllers);
  for (const JobResult& r : results) {
    if (r.job.sweep) continue;
    Acc& a = acc[r.job.scenario * controllers + r.job.controller];
    const RunMetrics& m = r.metrics;
    ++a.runs;
    a.collisions += m.collisions;
    a.successes += m.success ? 1 : 0;
    a.speed.add(m.avg_speed);
    a.ttg.add(m.time_to_goal);
    a.dv.add(m.dev_v);
    a.dw.add(m.dev_omega);
    a.dv_clear.add(m.dev_v_clear);
    a.dw_clear.add(m.dev_omega_clear);
    a.jerk.push_back(m.jerkiness);
    a.chair_caused += m.chair_caused;
    a.person_caused += m.person_caused;
    a.min_person.add(m.min_person_distance);
    a.intimate.add(m.intimate_share);
    a.personal.add(m.personal_share);
    a.frozen.add(m.time_frozen);
    a.lost.add(m.walking_lost);
  }
  std::vector<Summary> out;
  for (size_t s = 0; s < scenarios; ++s)
    for (size_t c = 0; c < controllers; ++c) {
      const Acc& a = acc[s * controllers + c];
      if (a.runs == 0) continue;
      Summary m;
      m.scenario = s;
      m.controller = c;
      m.runs = a.runs;
      m.avg_speed = a.speed.value();
      m.jerkiness = pool(a.jerk);
      m.collisions = a.collisions;
      m.successes = a.successes;
      m.time_to_goal = a.ttg.value();
      m.dev_v = a.dv.value();
      m.dev_omega = a.dw.value();
      m.dev_v_clear = a.dv_clear.value();
      m.dev_omega_clear = a.dw_clear.value();
      m.chair_caused = a.chair_caused;
      m.person_caused = a.person_caused;
      m.min_person_distance = a.min_person.value();
      m.intimate_share = a.intimate.value();
      m.personal_share = a.personal.value();
      m.time_frozen = a.frozen.value();
      m.walking_lost = a.lost.value();
      out.push_back(m);
    }
  return out;
}

std::vector<DoorPoint> door_points(const std::vector<JobResult>& results) {
  std::map<std::tuple<size_t, size_t, double>, DoorPoint> points;
  for (const JobResult& r : results) {
    if (!r.job.sweep) continue;
    DoorPoint& p = points[{r.job.scenario, r.job.controller, r.job.door_width}];
    p.scenario = r.job.scenario;
    p.controller = r.job.controller;
    p.width = r.job.door_width;
    ++p.runs;
    p.successes += r.metrics.success ? 1 : 0;
    p.collisions += r.metrics.collisions;
  }
  std::vector<DoorPoint> out;
  for (const auto& [key, p] : points) out.push_back(p);
  return out;
}

}  // namespace cdds::eval
