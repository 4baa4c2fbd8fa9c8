// The footprint guard's candidate commands and back-up timer (command_choice.hpp).
#include "cdds/deploy/command_choice.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cdds::deploy {

namespace {

// Back-up (step 6): a command asks to go forward above this share of v_max; the chair is at
// rest below this measured speed (m/s).
constexpr double kForwardShare = 0.05;
constexpr double kAtRest = 0.02;

}  // namespace

size_t command_candidates(double v, double omega, double v_max, double omega_max,
                          CommandCandidates* out) {
  constexpr std::array<double, 5> kScales = {1.0, 0.75, 0.5, 0.25, 0.0};
  constexpr int kTurns = 11;
  static_assert(kScales.size() * (kTurns + 1) == kMaxCandidates, "the grid's size");
  CommandCandidates& candidates = *out;
  size_t n = 0;
  for (double scale : kScales) {
    if (scale < 1 && v == 0) break;  // every scale of a stop is the same
    for (int t = 0; t <= kTurns; ++t) {
      const double o = t == kTurns ? omega : omega_max * (-1.0 + 2.0 * t / (kTurns - 1));
      if (scale == 1 && o == omega) continue;  // the command itself
      const double dv = (scale * v - v) / v_max, dw = (o - omega) / omega_max;
      candidates[n] = {dv * dv + dw * dw, scale * v, o, static_cast<int>(n)};
      ++n;
    }
  }
  std::sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(n),
            [](const CommandCandidate& a, const CommandCandidate& b) {
              return a.cost < b.cost || (a.cost == b.cost && a.order < b.order);
            });
  return n;
}

BackUp::BackUp(const GuardSpec& spec, double footprint_length, double control_period,
               double v_max)
    : after_(spec.backup_after),
      distance_(spec.backup_distance),
      speed_(spec.backup_speed),
      length_(footprint_length),
      period_(control_period),
      v_max_(v_max) {}

void BackUp::start(double v_user) {
  forward_ = v_user > kForwardShare * v_max_;
  if (!forward_) left_ = 0;  // the user let go: no back-up
}

void BackUp::count(double v_measured, double v_sent, bool backed_up, double driven) {
  const bool held = forward_ && !backed_up && std::abs(v_measured) < kAtRest && v_sent < kAtRest;
  blocked_ = held && after_ > 0 ? blocked_ + 1 : 0;
  if (blocked_ > 0 && blocked_ * period_ >= after_ - 1e-9) {
    // Only back where the LiDAR has seen: what the footprint covers now was ahead of it once
    // the chair has driven its length.
    blocked_ = 0;
    const double distance = std::min(distance_, driven - length_);
    left_ = std::max(0, static_cast<int>(std::floor(distance / (speed_ * period_) + 1e-9)));
  }
}

}  // namespace cdds::deploy
