#include "cdds/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdds::eval {

std::string outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kGoal: return "goal";
    case Outcome::kCollision: return "collision";
    case Outcome::kTimeout: return "timeout";
  }
  return "?";
}

MeanStd jerkiness(const std::vector<double>& left, const std::vector<double>& right,
                  const std::vector<double>& t) {
  MeanStd out;
  const size_t n = t.size();
  if (n < 2 || left.size() != n || right.size() != n) return out;
  double sum = 0, sum2 = 0;
  size_t count = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double dt = t[i + 1] - t[i];
    if (dt <= 0) continue;
    for (const double rate : {std::abs(left[i + 1] - left[i]) / dt,
                              std::abs(right[i + 1] - right[i]) / dt}) {
      sum += rate;
      sum2 += rate * rate;
      ++count;
    }
  }
  if (count == 0) return out;
  out.count = count;
  out.mean = sum / count;
  out.std = std::sqrt(std::max(0.0, sum2 / count - out.mean * out.mean));
  return out;
}

MeanStd pool(const std::vector<MeanStd>& parts) {
  MeanStd out;
  double sum = 0, sum2 = 0;
  for (const MeanStd& p : parts) {
    sum += p.mean * p.count;
    sum2 += (p.std * p.std + p.mean * p.mean) * p.count;
    out.count += p.count;
  }
  if (out.count == 0) return out;
  out.mean = sum / out.count;
  out.std = std::sqrt(std::max(0.0, sum2 / out.count - out.mean * out.mean));
  return out;
}

double average_forward_speed(const RunRecord& run) {
  if (run.steps.empty()) return 0;
  double sum = 0;
  for (const StepRecord& s : run.steps) sum += s.v;
  return sum / run.steps.size();
}

RunMetrics compute_metrics(const RunRecord& run, double clear_distance) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RunMetrics m;
  m.avg_speed = average_forward_speed(run);

  std::vector<double> l, r, t;
  l.reserve(run.steps.size());
  r.reserve(run.steps.size());
  t.reserve(run.steps.size());
  for (const StepRecord& s : run.steps) {
    l.push_back(s.wheel_left);
    r.push_back(s.wheel_right);
    t.push_back(s.t);
  }
  m.jerkiness = jerkiness(l, r, t);

  m.collisions = run.outcome == Outcome::kCollision ? 1 : 0;
  m.success = run.outcome == Outcome::kGoal;
  m.time_to_goal = m.success ? run.end_time : nan;

  double dv = 0, dw = 0, dv_clear = 0, dw_clear = 0;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const StepRecord& s = run.steps[i];
    if (i > 0) m.path_length += std::hypot(s.x - run.steps[i - 1].x, s.y - run.steps[i - 1].y);
    const double ev = std::abs(s.v_ref - s.v_user);
    const double ew = std::abs(s.omega_ref - s.omega_user);
    dv += ev;
    dw += ew;
    if (s.guarded) ++m.guarded_steps;
    if (std::min(s.nearest, s.nearest_person) > clear_distance) {
      dv_clear += ev;
      dw_clear += ew;
      ++m.clear_steps;
    }
  }
  const size_t n = run.steps.size();
  m.dev_v = n ? dv / n : nan;
  m.dev_omega = n ? dw / n : nan;
  m.dev_v_clear = m.clear_steps ? dv_clear / m.clear_steps : nan;
  m.dev_omega_clear = m.clear_steps ? dw_clear / m.clear_steps : nan;

  m.chair_caused = run.person_collision ? 1 : 0;
  m.person_caused = run.person_caused;
  m.walking_lost = run.walking_lost;
  m.min_person_distance = std::numeric_limits<double>::infinity();
  size_t intimate = 0, personal = 0;
  for (const StepRecord& s : run.steps) {
    m.min_person_distance = std::min(m.min_person_distance, s.nearest_person);
    intimate += s.nearest_person < kIntimateDistance ? 1 : 0;
    personal += s.nearest_person < kPersonalDistance ? 1 : 0;
    const bool pushing = std::abs(s.v_user) > kPushingSpeed || std::abs(s.omega_user) > kPushingTurn;
    if (pushing && std::abs(s.v) < kFrozenSpeed && std::abs(s.omega) < kFrozenTurn)
      m.time_frozen += run.dt;
  }
  m.intimate_share = n ? double(intimate) / n : nan;
  m.personal_share = n ? double(personal) / n : nan;
  return m;
}

}  // namespace cdds::eval
