#include "cdds/env/reward.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cdds/core/error.hpp"

using namespace cdds::env;

TEST(Reward, TermsMatchHandComputedValues) {
  RewardSpec s;
  s.k_c = 50;
  s.k_s = 2;
  s.k_ss = 4;
  s.d_s = 0.1;
  s.k_v = 0.1;
  s.epsilon = 0.05;
  s.k_omega = 0.5;
  s.alpha = 1;
  s.beta = 2;
  s.theta = 3;
  const RewardTerms t = compute_reward(s, false, 0.35, 0.8, 0.4, 0.5, -0.1);
  EXPECT_NEAR(t.r_s, 2 * std::tanh(4 * 0.25), 1e-12);  // Eq. 6
  EXPECT_NEAR(t.r_v, 0.1 / 0.4, 1e-12);                // Eq. 7, |dv| = 0.4 >= epsilon
  EXPECT_NEAR(t.r_omega, -0.5 * 0.6, 1e-12);           // Eq. 8
  EXPECT_NEAR(t.total, (1 * t.r_s + 2 * t.r_v + 3 * t.r_omega) / 6, 1e-12);  // Eq. 5
}

TEST(Reward, JerkPenaltyIsAddedOutsideTheWeightedMean) {
  RewardSpec s;
  const RewardTerms off = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 8.0);
  EXPECT_EQ(off.r_jerk, 0.0);  // K_j = 0 by default: the paper's reward
  s.k_jerk = 0.02;
  const RewardTerms on = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 8.0);
  EXPECT_NEAR(on.r_jerk, -0.16, 1e-12);
  EXPECT_NEAR(on.total, off.total - 0.16, 1e-12);
  EXPECT_EQ(compute_reward(s, true, 0.0, 0.6, 0.5, 0.2, 0.1, 8.0).total, -s.k_c);
}

TEST(Reward, GuardPenaltyChargesTheGuardsChangeOfTheCommand) {
  RewardSpec s;
  const RewardTerms off = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 0.0, 0.7);
  EXPECT_EQ(off.r_guard, 0.0);  // K_g = 0 by default
  s.k_guard = 2.0;
  const RewardTerms on = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 0.0, 0.7);
  EXPECT_NEAR(on.r_guard, -1.4, 1e-12);
  EXPECT_NEAR(on.total, off.total - 1.4, 1e-12);
  EXPECT_EQ(compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 0.0, 0.0).r_guard, 0.0);
}

TEST(Reward, CentringPenaltyChargesTheLateralAsymmetry) {
  RewardSpec s;
  const RewardTerms off = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 0.0, 0.0, 0.1);
  EXPECT_EQ(off.r_center, 0.0);  // K_m = 0 by default
  s.k_center = 2.0;
  const RewardTerms on = compute_reward(s, false, 0.5, 0.6, 0.5, 0.2, 0.1, 0.0, 0.0, 0.1);
  EXPECT_NEAR(on.r_center, -0.2, 1e-12);
  EXPECT_NEAR(on.total, off.total - 0.2, 1e-12);
}

TEST(Reward, LateralAsymmetryComparesTheSidesWithinRange) {
  // 360 beams over 180 degrees, beam 0 on the right; nothing in view but what is set.
  std::vector<float> scan(360, 6.0f);
  auto beam_at = [](double degrees) { return static_cast<int>((degrees + 90.0) * 2.0); };
  EXPECT_EQ(lateral_asymmetry(scan.data(), 360, M_PI, 0.8), 0.0);
  scan[beam_at(60)] = 0.30f;  // left, 60 degrees
  EXPECT_EQ(lateral_asymmetry(scan.data(), 360, M_PI, 0.8), 0.0);  // the right side is open
  scan[beam_at(-45)] = 0.45f;  // right, 45 degrees
  EXPECT_NEAR(lateral_asymmetry(scan.data(), 360, M_PI, 0.8), 0.15, 1e-6);
  scan[beam_at(-10)] = 0.10f;  // straight ahead-ish: not a side
  EXPECT_NEAR(lateral_asymmetry(scan.data(), 360, M_PI, 0.8), 0.15, 1e-6);
  EXPECT_EQ(lateral_asymmetry(scan.data(), 360, M_PI, 0.4), 0.0);  // 0.45 m is beyond range
  EXPECT_EQ(lateral_asymmetry(scan.data(), 360, 2.0, 0.8), 0.0);  // the scan misses the sides
}

TEST(Reward, SmallSpeedErrorIsCappedByEpsilon) {
  RewardSpec s;
  const RewardTerms t = compute_reward(s, false, 1.0, 0.5, 0.49, 0, 0);
  EXPECT_NEAR(t.r_v, s.k_v / s.epsilon, 1e-12);
  EXPECT_NEAR(t.r_omega, 0, 1e-12);
}

TEST(Reward, NegativeInsideTheSafetyDistance) {
  RewardSpec s;
  EXPECT_LT(compute_reward(s, false, 0.05, 0, 0, 0, 0).r_s, 0);
  EXPECT_NEAR(compute_reward(s, false, s.d_s, 0, 0, 0, 0).r_s, 0, 1e-12);
  EXPECT_GT(compute_reward(s, false, 0.2, 0, 0, 0, 0).r_s, 0);
}

TEST(Reward, CollisionGivesMinusKc) {
  RewardSpec s;
  EXPECT_DOUBLE_EQ(compute_reward(s, true, 0.0, 1, 1, 0, 0).total, -s.k_c);
}

TEST(Reward, DefaultsKeepTermsFarBelowKc) {
  RewardSpec s;
  // The extremes of every term over commands in [0, 1] x [-1, 1] and any distance.
  const double rs = s.k_s, rv = s.k_v / s.epsilon, ro = s.k_omega * 2.0;
  EXPECT_LT(rs + rv + ro, s.k_c / 20);
}

TEST(Reward, ParsesStrictly) {
  auto doc = cdds::io::YamlDoc::from_string("reward:\n  k_c: 10\n  colour: 3\n", "r.yaml");
  cdds::io::MapReader root(doc, doc.root(), "");
  cdds::io::MapReader r = root.map("reward");
  try {
    parse_reward(r);
    FAIL() << "no error";
  } catch (const cdds::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "r.yaml:3: reward.colour: unknown key");
  }
}
