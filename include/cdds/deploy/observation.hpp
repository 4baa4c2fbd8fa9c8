// The observation contract between the environment that trains a policy and the deployment
// library that runs it. Header-only and dependency-free, so that both sides compute the very
// same numbers (docs/formats.md, "Observation").
//
// Observation (lidar_bins + 4 floats, + lidar_bins per history lag):
//   obs[g]        = min over beams i with floor(i * bins / beams) == g of
//                   clip(range_i, range_min, range_max), divided by range_max      (g < bins)
//   obs[bins + 0] = v_user / v_max
//   obs[bins + 1] = omega_user / omega_max
//   obs[bins + 2] = v_chair / v_max
//   obs[bins + 3] = omega_chair / omega_max
// With history lags l_1 < ... < l_k (control steps; meta/obs_history, env.observation.history),
// k more groups of `bins` entries follow: the obs[0, bins) of l_j steps before, for j = 1..k.
// Before an episode has l_j steps, the oldest there is stands in (the first, at rest). Meant for
// what leaves the 180-degree view while the chair's sides can still hit it (a door jamb beside
// the chair); docs/training.md, "Fifth pass", has what it did.
// Beam 0 is the rightmost; beam i points at -fov/2 + (i + 0.5) * fov / beams (rad).
// A beam reading +inf (no return) counts as range_max; a NaN reading is ignored (a bin whose
// beams are all NaN reads range_max).
//
// Action mappings, from an actor output a in [-1, 1]^2 (clipped):
//   absolute (paper Eq. 4):
//     V_ref = v_max * (a1 + 1) / 2   (m/s, never backwards: the LiDAR does not see behind)
//     Omega_ref = omega_max * a2     (rad/s, positive = left)
//   residual (a correction of the user's command; a = 0 passes the joystick through):
//     V_ref = clip(V_user + v_max * a1, 0, v_max)
//     Omega_ref = clip(Omega_user + 2 omega_max * a2, -omega_max, omega_max)
//   Both reach every command in [0, v_max] x [-omega_max, omega_max] whatever the user asks.
// A non-finite actor output (NaN inputs) maps to a stop (0, 0).
//
// Output low-pass filter (off unless alpha > 0): y_k = a_k y_{k-1} + (1 - a_k) x_k on both
// commands, the first of an episode passing through, with a_k = alpha, or with a fade range
// F > 0, a_k = alpha * min(1, r / F) for r the nearest range below: the filter smooths where
// there is room and lets the commands through at once close to obstacles.
//
// Authority arbitration (shared control; off unless free_range > 0), applied last, after the
// output low-pass filter: with r the nearest range of the clipped scan (m, the minimum over the
// bins) the actor's share of the command is
//   w = 1 for r <= full_range, 0 for r >= free_range, (free_range - r) / (free_range -
//   full_range) between,
//   V_ref = w V_actor + (1 - w) V_user,  Omega_ref = w Omega_actor + (1 - w) Omega_user,
// so that with nothing ahead within free_range the joystick passes through unchanged.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace cdds::deploy {

// Number of extra observation entries after the LiDAR bins (user command, chair speeds).
constexpr int kSpeedInputs = 4;

// The longest history lag (control steps) an observation may look back.
constexpr int kMaxHistoryLag = 1000;

// "lidar_bins[21],v_user,omega_user,v_chair,omega_chair" for bins = 21, followed by
// ",lidar_bins_lag5[21],lidar_bins_lag20[21]" for history lags {5, 20}.
inline std::string observation_layout(int bins, const std::vector<int>& history = {}) {
  const std::string n = "[" + std::to_string(bins) + "]";
  std::string s = "lidar_bins" + n + ",v_user,omega_user,v_chair,omega_chair";
  for (int lag : history) s += ",lidar_bins_lag" + std::to_string(lag) + n;
  return s;
}

// Entries of an observation with `bins` LiDAR bins and `lags` history lags: bins + 4 + bins per
// lag.
inline int observation_size(int bins, size_t lags) {
  return bins * (1 + static_cast<int>(lags)) + kSpeedInputs;
}

// Why `history` is not a valid list of lags (strictly increasing, each in [1, kMaxHistoryLag]);
// "" if it is.
inline std::string history_error(const std::vector<int>& history) {
  for (size_t j = 0; j < history.size(); ++j) {
    if (history[j] < 1 || history[j] > kMaxHistoryLag)
      return "lags must be in [1, " + std::to_string(kMaxHistoryLag) + "] control steps, got " +
             std::to_string(history[j]);
    if (j > 0 && history[j] <= history[j - 1]) return "lags must be strictly increasing";
  }
  return "";
}

// The normalised LiDAR bins of the last steps, for the history part of the observation. The
// environment and the deployed Policy both keep one, so that they feed the actor the same numbers.
class BinHistory {
 public:
  BinHistory() = default;
  // `lags` valid (history_error); none = no history.
  BinHistory(int bins, std::vector<int> lags)
      : bins_(bins), lags_(std::move(lags)), depth_(lags_.empty() ? 0 : lags_.back() + 1) {
    ring_.assign(static_cast<size_t>(depth_) * static_cast<size_t>(bins_), 0.0f);
  }
  // Floats write() fills: bins x lags.
  int size() const { return bins_ * static_cast<int>(lags_.size()); }
  // A new episode: the next push fills every slot.
  void clear() { filled_ = false; }
  // This step's normalised bins (obs[0, bins)).
  void push(const float* bins) {
    if (depth_ == 0) return;
    if (!filled_) {
      for (int k = 0; k < depth_; ++k) std::copy(bins, bins + bins_, slot(k));
      head_ = 0;
      filled_ = true;
      return;
    }
    head_ = (head_ + 1) % depth_;
    std::copy(bins, bins + bins_, slot(head_));
  }
  // For each lag l, the bins pushed l pushes before the last one, into out[0, size()).
  void write(float* out) const {
    for (size_t j = 0; j < lags_.size(); ++j) {
      const float* from = ring_.data() + static_cast<size_t>((head_ - lags_[j] + depth_) % depth_) *
                                             static_cast<size_t>(bins_);
      std::copy(from, from + bins_, out + j * static_cast<size_t>(bins_));
    }
  }

 private:
  float* slot(int k) { return ring_.data() + static_cast<size_t>(k) * static_cast<size_t>(bins_); }

  int bins_ = 0;
  std::vector<int> lags_;
  int depth_ = 0;  // slots: the longest lag + 1
  std::vector<float> ring_;
  int head_ = 0;   // the slot of the last push
  bool filled_ = false;
};

// Bins a scan of `beams` ranges (m) into `bins` minima (m), each clipped to [range_min,
// range_max]. `out` holds `bins` floats. Requires 1 <= bins <= beams.
inline void bin_scan(const float* ranges, int beams, int bins, float range_min, float range_max,
                     float* out) {
  for (int g = 0; g < bins; ++g) out[g] = range_max;
  for (int i = 0; i < beams; ++i) {
    const float r = ranges[i];
    if (std::isnan(r)) continue;
    const int g = static_cast<int>((static_cast<long long>(i) * bins) / beams);
    const float clipped = std::min(std::max(r, range_min), range_max);
    out[g] = std::min(out[g], clipped);
  }
}

// Fills the bins + 4 observation entries from bin minima (m) and the speeds (m/s, rad/s).
inline void fill_observation(const float* bins_m, int bins, float range_min, float range_max,
                             double v_user, double omega_user, double v_chair, double omega_chair,
                             double v_max, double omega_max, float* obs) {
  const float inv_range = 1.0f / range_max;
  for (int g = 0; g < bins; ++g) {
    const float r = std::isnan(bins_m[g]) ? range_max : bins_m[g];
    obs[g] = std::min(std::max(r, range_min), range_max) * inv_range;
  }
  obs[bins + 0] = static_cast<float>(v_user / v_max);
  obs[bins + 1] = static_cast<float>(omega_user / omega_max);
  obs[bins + 2] = static_cast<float>(v_chair / v_max);
  obs[bins + 3] = static_cast<float>(omega_chair / omega_max);
}

// Eq. 4: (V_ref, Omega_ref) in (m/s, rad/s) from an actor output, clipped to [-1, 1] first. A
// non-finite output (from non-finite inputs) maps to a stop: V_ref = 0, Omega_ref = 0.
inline void map_action(float a1, float a2, double v_max, double omega_max, double* v_ref,
                       double* omega_ref) {
  const bool finite = std::isfinite(a1) && std::isfinite(a2);
  const double c1 = finite ? std::min(std::max(static_cast<double>(a1), -1.0), 1.0) : -1.0;
  const double c2 = finite ? std::min(std::max(static_cast<double>(a2), -1.0), 1.0) : 0.0;
  *v_ref = v_max * (c1 + 1.0) / 2.0;
  *omega_ref = omega_max * c2;
}

// How an actor's output becomes (V_ref, Omega_ref); see the mappings above.
enum class ActionMode { kAbsolute, kResidual };

// The residual mapping: the actor output corrects the user's command (m/s, rad/s).
inline void map_residual_action(float a1, float a2, double v_user, double omega_user,
                                double v_max, double omega_max, double* v_ref,
                                double* omega_ref) {
  if (!(std::isfinite(a1) && std::isfinite(a2))) {
    *v_ref = 0.0;
    *omega_ref = 0.0;
    return;
  }
  const double c1 = std::min(std::max(static_cast<double>(a1), -1.0), 1.0);
  const double c2 = std::min(std::max(static_cast<double>(a2), -1.0), 1.0);
  *v_ref = std::min(std::max(v_user + v_max * c1, 0.0), v_max);
  *omega_ref = std::min(std::max(omega_user + 2.0 * omega_max * c2, -omega_max), omega_max);
}

// Either mapping, as `mode` says.
inline void map_action(ActionMode mode, float a1, float a2, double v_user, double omega_user,
                       double v_max, double omega_max, double* v_ref, double* omega_ref) {
  if (mode == ActionMode::kResidual) {
    map_residual_action(a1, a2, v_user, omega_user, v_max, omega_max, v_ref, omega_ref);
  } else {
    map_action(a1, a2, v_max, omega_max, v_ref, omega_ref);
  }
}

// The nearest range (m) of n binned minima or of a raw scan (the same number), each clipped to
// [range_min, range_max] (a NaN entry reads range_max, as in fill_observation): the r of the
// output filter's fade and of the authority arbitration.
inline float nearest_range(const float* bins_m, int bins, float range_min, float range_max) {
  float r = range_max;
  for (int g = 0; g < bins; ++g) {
    if (std::isnan(bins_m[g])) continue;
    r = std::min(r, std::max(bins_m[g], range_min));
  }
  return r;
}

// The output filter's coefficient a_k (see "Output low-pass filter" above) at nearest range r
// (m). fade_range <= 0: alpha at every range; a NaN range gives 0.
inline double filter_coefficient(double alpha, double r, double fade_range) {
  if (!(fade_range > 0) || r >= fade_range) return alpha;
  if (!(r > 0)) return 0.0;
  return alpha * r / fade_range;
}

// The actor's share w in [0, 1] of the command (see "Authority arbitration" above) at nearest
// range r (m). free_range <= 0 turns the arbitration off (w = 1); a NaN range gives w = 1.
inline double actor_authority(double r, double full_range, double free_range) {
  if (!(free_range > 0) || !(r > full_range)) return 1.0;
  if (r >= free_range) return 0.0;
  return (free_range - r) / (free_range - full_range);
}

}  // namespace cdds::deploy
