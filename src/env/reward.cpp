#include "cdds/env/reward.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::env {

RewardSpec parse_reward(io::MapReader& r) {
  RewardSpec s;
  s.k_c = r.get_in<double>("k_c", s.k_c, 0.0, 1e9);
  s.k_s = r.get_in<double>("k_s", s.k_s, 0.0, 1e9);
  s.k_ss = r.get_in<double>("k_ss", s.k_ss, 0.0, 1e9);
  s.d_s = r.get_in<double>("d_s", s.d_s, 0.0, 100.0);
  s.k_v = r.get_in<double>("k_v", s.k_v, 0.0, 1e9);
  s.epsilon = r.get_in<double>("epsilon", s.epsilon, 1e-9, 100.0);
  s.k_omega = r.get_in<double>("k_omega", s.k_omega, 0.0, 1e9);
  s.alpha = r.get_in<double>("alpha", s.alpha, 0.0, 1e9);
  s.beta = r.get_in<double>("beta", s.beta, 0.0, 1e9);
  s.theta = r.get_in<double>("theta", s.theta, 0.0, 1e9);
  s.k_jerk = r.get_in<double>("k_jerk", s.k_jerk, 0.0, 1e9);
  s.k_guard = r.get_in<double>("k_guard", s.k_guard, 0.0, 1e9);
  s.k_center = r.get_in<double>("k_center", s.k_center, 0.0, 1e9);
  s.center_range = r.get_in<double>("center_range", s.center_range, 0.0, 100.0);
  if (!(s.alpha + s.beta + s.theta > 0)) r.fail("theta", "alpha + beta + theta must be positive");
  r.finish();
  return s;
}

RewardTerms compute_reward(const RewardSpec& s, bool collision, double d, double v_user,
                           double v_cmd, double omega_user, double omega_cmd, double jerk,
                           double guard, double asymmetry) {
  RewardTerms t;
  t.r_s = s.k_s * std::tanh(s.k_ss * (d - s.d_s));
  const double dv = std::abs(v_user - v_cmd);
  t.r_v = dv >= s.epsilon ? s.k_v / dv : s.k_v / s.epsilon;
  t.r_omega = -s.k_omega * std::abs(omega_user - omega_cmd);
  t.r_jerk = -s.k_jerk * jerk;
  t.r_guard = -s.k_guard * guard;
  t.r_center = -s.k_center * asymmetry;
  t.total = collision ? -s.k_c
                      : (s.alpha * t.r_s + s.beta * t.r_v + s.theta * t.r_omega) /
                                (s.alpha + s.beta + s.theta) +
                            t.r_jerk + t.r_guard + t.r_center;
  return t;
}

double lateral_asymmetry(const float* ranges, int beams, double fov, double range) {
  constexpr double kPi = 3.14159265358979323846;
  if (beams < 1 || fov < kPi) return 0.0;
  double left = range, right = range;
  bool seen_left = false, seen_right = false;
  for (int i = 0; i < beams; ++i) {
    const double a = -fov / 2 + (i + 0.5) * fov / beams;  // rad, 0 ahead, left positive
    const double side = std::abs(a);
    if (side < kPi / 6 || side > kPi / 2) continue;
    const double r = ranges[i];
    if (!(r < range)) continue;
    if (a > 0) {
      left = std::min(left, r);
      seen_left = true;
    } else {
      right = std::min(right, r);
      seen_right = true;
    }
  }
  return seen_left && seen_right ? std::abs(left - right) : 0.0;
}

}  // namespace cdds::env
