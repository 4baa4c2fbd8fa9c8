// The reward of the paper, Eqs. 5-8:
//   r = -K_c                                                  if a collision happened
//   r = (alpha R_s + beta R_v + theta R_omega) / (alpha + beta + theta)   otherwise
//   R_s = K_s tanh(K_ss (d - D_s))                            (Eq. 6)
//   R_v = K_v / |v_u - v_a| if |v_u - v_a| >= epsilon else K_v / epsilon   (Eq. 7)
//   R_omega = -K_omega |omega_u - omega_a|                    (Eq. 8)
// d is the exact footprint-to-obstacle distance, v_a / omega_a the commands after Eq. 4.
// Our addition, off by default: a jerk penalty outside the weighted mean, for smoother driving
// (the fix the paper names for its policy's jerkiness, Sec. 5):
//   r -= K_j J,  J = (|l_k - l_{k-1}| + |r_k - r_{k-1}|) / (2 dt)   (rad/s^2, Eq. 9 for one step)
// with l, r the wheel speed references of this step and the previous one. And with the footprint
// guard in training (env.guard), a penalty for the guard's interventions, also off by default:
//   r -= K_g G,  G = |V_guarded - V| / v_max + |Omega_guarded - Omega| / omega_max
// with (V, Omega) the command before the guard, so that the policy learns not to need it. And a
// centring penalty, off by default, for lining up with a door or hallway before reaching it:
//   r -= K_m |d_l - d_r|  when both d_l and d_r are below center_range
// with d_l, d_r the least LiDAR ranges 30-90 degrees to the left and to the right.
#pragma once

#include "cdds/io/yaml_reader.hpp"

namespace cdds::env {

// Defaults keep every term within [-1, 1] for commands in [0, 1] m/s x [-1, 1] rad/s, so that
// R_s + R_v + R_omega lies in [-2, 2] << K_c = 100: one collision outweighs ~150 perfect steps,
// and no episode can earn back a crash by following the user (paper, Sec. 3).
struct RewardSpec {
  double k_c = 100.0;     // collision penalty K_c (reward -K_c); default 100
  double k_s = 1.0;       // scale K_s of the safety term, R_s in [-K_s, K_s]; default 1
  double k_ss = 10.0;     // 1/m, strictness K_ss: R_s saturates ~0.25 m beyond D_s; default 10
  double d_s = 0.1;       // m, safety distance D_s (Table A1); default 0.1
  double k_v = 0.05;      // m/s, K_v of the forward-speed term; R_v <= K_v/epsilon = 1; 0.05
  double epsilon = 0.05;  // m/s, epsilon of Eq. 7; default 0.05
  double k_omega = 0.5;   // s/rad, K_omega: R_omega in [-1, 0] for |dOmega| <= 2; default 0.5
  double alpha = 1.0;     // weight of R_s; default 1
  double beta = 1.0;      // weight of R_v; default 1
  double theta = 1.0;     // weight of R_omega; default 1
  double k_jerk = 0.0;    // s^2/rad, K_j of the jerk penalty; 0 = off (default)
  double k_guard = 0.0;   // K_g of the guard-intervention penalty; 0 = off (default)
  double k_center = 0.0;  // 1/m, K_m of the centring penalty; 0 = off (default)
  double center_range = 0.8;  // m, both sides nearer than this for the penalty; default 0.8
};

// Reads a `reward:` mapping and calls r.finish().
RewardSpec parse_reward(io::MapReader& r);

struct RewardTerms {
  double r_s = 0;      // Eq. 6
  double r_v = 0;      // Eq. 7
  double r_omega = 0;  // Eq. 8
  double r_jerk = 0;   // -K_j J, the jerk penalty (0 when off)
  double r_guard = 0;  // -K_g G, the guard-intervention penalty (0 when off)
  double r_center = 0;  // -K_m |d_l - d_r|, the centring penalty (0 when off)
  double total = 0;    // Eq. 5
};

// d in m; speeds in m/s and rad/s; jerk J in rad/s^2 (0 on an episode's first step); guard G
// the guard's normalised change of the command (0 without a guard); asymmetry |d_l - d_r| (m,
// 0 unless both sides are within center_range; lateral_asymmetry computes it).
RewardTerms compute_reward(const RewardSpec& s, bool collision, double d, double v_user,
                           double v_cmd, double omega_user, double omega_cmd, double jerk = 0.0,
                           double guard = 0.0, double asymmetry = 0.0);

// |d_l - d_r| of the centring penalty for a scan of `beams` ranges over `fov` rad (beam 0 on the
// right), or 0 when either side has nothing within `range` m or the scan does not reach 90
// degrees to a side.
double lateral_asymmetry(const float* ranges, int beams, double fov, double range);

}  // namespace cdds::env
