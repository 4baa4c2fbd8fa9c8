#include "cdds/env/wheelchair_env.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"

using namespace cdds;
using namespace cdds::env;

namespace {

std::string maze() { return std::string(CDDS_SOURCE_DIR) + "/worlds/maze_10x10.yaml"; }

// A corridor world with the chair facing a wall 3 m ahead. ctest runs every test case as its own
// process, several at once: the name carries the process id, so that no test truncates the file
// while another reads it.
std::string write_wall_world() {
  const std::string path =
      testing::TempDir() + "/wall_world_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "name: wall\narena: {width: 5, height: 3}\nstart: {pose: [1, 1.5, 0]}\n";
  return path;
}

std::shared_ptr<const WheelchairEnvConfig> config_from(const std::string& yaml) {
  auto doc = io::YamlDoc::from_string(yaml, "cfg.yaml");
  io::MapReader root(doc, doc.root(), "");
  io::MapReader env = root.map("env");
  return std::make_shared<const WheelchairEnvConfig>(parse_wheelchair_env(env, ""));
}

}  // namespace

TEST(WheelchairEnv, ObservationLayout) {
  auto cfg = config_from("env:\n  world: " + maze() + "\n  lidar: {noise_sigma: 0}\n");
  WheelchairEnv e(cfg);
  EXPECT_EQ(e.obs_dim(), 25);
  EXPECT_EQ(e.act_dim(), 2);
  Vec obs = e.reset(3);
  ASSERT_EQ(obs.size(), 25);
  std::vector<float> bins(21);
  const auto& s = e.simulation();
  lidar_bins(s.scan().data(), 360, 21, 0.05f, 6.f, bins.data());
  for (int g = 0; g < 21; ++g) EXPECT_FLOAT_EQ(obs[g], bins[g]);
  EXPECT_FLOAT_EQ(obs[21], static_cast<float>(e.info().v_user));
  EXPECT_FLOAT_EQ(obs[22], static_cast<float>(e.info().omega_user));
  Vec a(2);
  a << 0.2f, -0.4f;
  double v_user = 0, omega_user = 0;
  for (int k = 0; k < 5; ++k) {
    v_user = obs[21];
    omega_user = obs[22];
    const StepResult r = e.step(a);
    ASSERT_FALSE(r.terminated);
    obs = r.obs;
    EXPECT_NEAR(e.info().v_cmd, 0.6, 1e-6);          // Eq. 4
    EXPECT_NEAR(e.info().omega_cmd, -0.4, 1e-6);
    EXPECT_NEAR(e.info().v_user, v_user, 1e-6);      // the command the agent saw
    EXPECT_NEAR(e.info().omega_user, omega_user, 1e-6);
    EXPECT_FLOAT_EQ(obs[23], static_cast<float>(s.v()));
    EXPECT_FLOAT_EQ(obs[24], static_cast<float>(s.omega()));
    EXPECT_NEAR(r.extras[0], std::abs(0.6 - v_user), 1e-6);
    EXPECT_NEAR(r.extras[1], std::abs(-0.4 - omega_user), 1e-6);
    EXPECT_NEAR(r.reward, e.info().reward.total, 1e-6);
  }
  EXPECT_EQ(e.extra_names(), (std::vector<std::string>{"dev_v", "dev_omega"}));
}

TEST(WheelchairEnv, HistoryAppendsTheBinsOfEarlierSteps) {
  auto cfg = config_from("env:\n  world: " + maze() +
                         "\n  lidar: {noise_sigma: 0}\n  observation: {history: [1, 3]}\n");
  WheelchairEnv e(cfg);
  EXPECT_EQ(e.obs_dim(), 21 * 3 + 4);
  std::vector<Vec> seen = {e.reset(3)};
  auto bins_of = [](const Vec& o) { return Vec(o.head(21)); };
  // At reset, both lags repeat the first scan (the chair at rest).
  EXPECT_EQ(Vec(seen[0].segment(25, 21)), bins_of(seen[0]));
  EXPECT_EQ(Vec(seen[0].segment(46, 21)), bins_of(seen[0]));
  Vec a(2);
  a << 0.0f, 0.6f;  // turning: the scan changes every step
  for (int k = 1; k <= 6; ++k) {
    const StepResult r = e.step(a);
    ASSERT_FALSE(r.terminated);
    seen.push_back(r.obs);
    EXPECT_EQ(Vec(r.obs.segment(25, 21)), bins_of(seen[k - 1])) << "lag 1 at step " << k;
    EXPECT_EQ(Vec(r.obs.segment(46, 21)), bins_of(seen[std::max(0, k - 3)])) << "lag 3 at step " << k;
  }
  EXPECT_NE(bins_of(seen[6]), bins_of(seen[3]));
  // A new episode starts its history afresh.
  const Vec first = e.reset(4);
  EXPECT_EQ(Vec(first.segment(46, 21)), bins_of(first));
}

TEST(WheelchairEnv, CollisionEndsTheEpisodeWithMinusKc) {
  auto cfg = config_from("env:\n  world: " + write_wall_world() + "\n  reward: {k_c: 42}\n");
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec full(2);
  full << 1.f, 0.f;
  StepResult r;
  int steps = 0;
  do {
    r = e.step(full);
    ++steps;
  } while (!r.terminated && !r.truncated && steps < 200);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(e.info().collision);
  EXPECT_FLOAT_EQ(r.reward, -42.f);
  EXPECT_GT(steps, 20);  // 3.45 m at <= 1 m/s
}

TEST(WheelchairEnv, TheGuardStopsTheChairBeforeTheWallAndItsInterventionsCost) {
  // Full speed at the wall of CollisionEndsTheEpisodeWithMinusKc, with the guard: no collision,
  // the guard's changes of the command charged by K_g.
  auto cfg = config_from("env:\n  world: " + write_wall_world() +
                         "\n  guard: {}\n  reward: {k_guard: 2}\n");
  EXPECT_DOUBLE_EQ(cfg->guard.horizon, 0.1);  // the section's defaults
  EXPECT_DOUBLE_EQ(cfg->guard.margin, 0.03);
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec full(2);
  full << 1.f, 0.f;
  int guarded = 0;
  for (int k = 0; k < 200; ++k) {
    const StepResult r = e.step(full);
    ASSERT_FALSE(r.terminated) << "collision at step " << k;
    const RewardTerms& t = e.info().reward;
    if (e.info().v_cmd < 0.99) {
      ++guarded;
      EXPECT_LT(t.r_guard, 0.0) << "step " << k;
      // v_max = omega_max = 1; the action asked (1 m/s, 0 rad/s)
      EXPECT_NEAR(t.r_guard, -2.0 * ((1.0 - e.info().v_cmd) + std::abs(e.info().omega_cmd)),
                  1e-9)
          << "step " << k;
    } else {
      EXPECT_EQ(t.r_guard, 0.0) << "step " << k;
    }
  }
  EXPECT_GT(guarded, 100);  // it stands before the wall, held there by the guard
  EXPECT_GT(e.info().nearest_distance, 0.0);
}

TEST(WheelchairEnv, TruncatesAtMaxSteps) {
  auto cfg = config_from("env:\n  world: " + write_wall_world() + "\n  max_steps: 7\n");
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec stop(2);
  stop << -1.f, 0.f;  // V = 0
  for (int k = 1; k <= 7; ++k) {
    const StepResult r = e.step(stop);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, k == 7);
  }
}

TEST(WheelchairEnv, OutputFilterLowPassesTheCommandsAndRestartsEachEpisode) {
  auto cfg = config_from("env:\n  world: " + write_wall_world() + "\n  output_filter: 0.75\n");
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec go(2), stop(2);
  go << 1.f, 1.f;     // V = v_max = 1, Omega = 1
  stop << -1.f, 0.f;  // V = 0, Omega = 0
  e.step(go);  // the first command of an episode passes through
  EXPECT_DOUBLE_EQ(e.info().v_cmd, 1.0);
  EXPECT_DOUBLE_EQ(e.info().omega_cmd, 1.0);
  e.step(stop);  // y = 0.75 * 1 + 0.25 * 0
  EXPECT_DOUBLE_EQ(e.info().v_cmd, 0.75);
  EXPECT_DOUBLE_EQ(e.info().omega_cmd, 0.75);
  e.step(stop);
  EXPECT_DOUBLE_EQ(e.info().v_cmd, 0.5625);
  e.reset(2);
  e.step(stop);
  EXPECT_DOUBLE_EQ(e.info().v_cmd, 0.0);
  EXPECT_THROW(config_from("env:\n  world: " + write_wall_world() + "\n  output_filter: 1\n"),
               InputError);
}

TEST(WheelchairEnv, OutputFilterFadesOutBelowItsFadeRange) {
  // The nearest return is 1.5 m away (the side walls, no noise): alpha = 0.8 * 1.5 / 3 = 0.4.
  auto cfg = config_from("env:\n  world: " + write_wall_world() +
                         "\n  lidar: {noise_sigma: 0}\n  output_filter: 0.8\n"
                         "  output_filter_fade_range: 3\n");
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec go(2), stop(2);
  go << 1.f, 1.f;
  stop << -1.f, 0.f;
  e.step(go);
  e.step(stop);
  EXPECT_NEAR(e.info().v_cmd, 0.4, 1e-3);
  EXPECT_THROW(config_from("env:\n  world: " + write_wall_world() +
                           "\n  output_filter_fade_range: -1\n"),
               InputError);
}

TEST(WheelchairEnv, ArbitrationBlendsTheActorWithTheUserByTheNearestRange) {
  // The chair starts 1.5 m from the side walls (the nearest LiDAR return, no noise).
  const std::string base =
      "env:\n  world: " + write_wall_world() + "\n  lidar: {noise_sigma: 0}\n  arbitration: ";
  Vec go(2);
  go << 1.f, 1.f;  // V = 1, Omega = 1
  {
    WheelchairEnv e(config_from(base + "{full_range: 1, free_range: 2}\n"));
    e.reset(1);
    e.step(go);  // w = (2 - 1.5) / (2 - 1) = 0.5
    EXPECT_NEAR(e.info().v_cmd, 0.5 * 1 + 0.5 * e.info().v_user, 1e-3);
    EXPECT_NEAR(e.info().omega_cmd, 0.5 * 1 + 0.5 * e.info().omega_user, 1e-3);
  }
  {
    WheelchairEnv e(config_from(base + "{full_range: 0.5, free_range: 1.2}\n"));
    e.reset(1);
    e.step(go);  // nothing within 1.2 m: the user's command exactly
    EXPECT_DOUBLE_EQ(e.info().v_cmd, e.info().v_user);
    EXPECT_DOUBLE_EQ(e.info().omega_cmd, e.info().omega_user);
  }
  {
    WheelchairEnv e(config_from(base + "{free_range: 0}\n"));  // off
    e.reset(1);
    e.step(go);
    EXPECT_DOUBLE_EQ(e.info().v_cmd, 1.0);
  }
  try {
    config_from(base + "{full_range: 2, free_range: 1.5}\n");
    ADD_FAILURE() << "full_range above free_range was accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("env.arbitration.full_range"), std::string::npos)
        << err.what();
  }
  EXPECT_THROW(config_from(base + "{free_range: 1.5, far: 3}\n"), InputError);
}

TEST(WheelchairEnv, ResidualActionsCorrectTheUsersCommand) {
  auto cfg = config_from("env:\n  world: " + maze() + "\n  action_mode: residual\n");
  WheelchairEnv e(cfg);
  e.reset(3);
  Vec zero = Vec::Zero(2), slower(2);
  slower << -0.25f, 0.1f;
  for (int k = 0; k < 20; ++k) {
    const double v_user = e.info().v_user, omega_user = e.info().omega_user;
    const StepResult r = e.step(k % 2 == 0 ? zero : slower);
    const StepInfo& in = e.info();
    EXPECT_EQ(in.v_user, v_user);
    if (k % 2 == 0) {  // a = 0 passes the joystick through
      EXPECT_NEAR(in.v_cmd, v_user, 1e-6);
      EXPECT_NEAR(in.omega_cmd, omega_user, 1e-6);
      EXPECT_NEAR(r.extras[0], 0.0, 1e-6);
    } else {
      EXPECT_NEAR(in.v_cmd, std::clamp(v_user - 0.25, 0.0, 1.0), 1e-6);
      EXPECT_NEAR(in.omega_cmd, std::clamp(omega_user + 0.2, -1.0, 1.0), 1e-6);
    }
    if (r.terminated) break;
  }
  EXPECT_THROW(config_from("env:\n  world: " + maze() + "\n  action_mode: relative\n"),
               InputError);
}

TEST(WheelchairEnv, JerkPenaltyChargesTheChangeOfWheelCommands) {
  auto cfg = config_from("env:\n  world: " + write_wall_world() +
                         "\n  reward: {k_jerk: 0.05}\n");
  WheelchairEnv e(cfg);
  e.reset(1);
  Vec go(2), turn(2);
  go << 0.f, 0.f;     // V = 0.5, Omega = 0
  turn << 0.f, 0.5f;  // V = 0.5, Omega = 0.5
  e.step(go);
  EXPECT_EQ(e.info().reward.r_jerk, 0.0);  // nothing to compare the first command with
  const sim::WheelCommands before = e.info().wheel_commands;
  e.step(turn);
  const sim::WheelCommands after = e.info().wheel_commands;
  const double jerk = (std::abs(after.left - before.left) + std::abs(after.right - before.right)) /
                      (2 * cfg->chair->control_period);
  EXPECT_GT(jerk, 0.0);
  EXPECT_NEAR(e.info().reward.r_jerk, -0.05 * jerk, 1e-9);
  e.step(turn);
  EXPECT_NEAR(e.info().reward.r_jerk, 0.0, 1e-9);  // a steady command costs nothing
}

TEST(WheelchairEnv, SameSeedSameActionsBitIdentical) {
  auto cfg = config_from("env:\n  world: " + maze() +
                         "\n  user: {tremor: {probability: 1}}\n");
  WheelchairEnv a(cfg), b(cfg);
  for (uint64_t seed : {4u, 17u}) {
    Vec oa = a.reset(seed);
    b.reset(seed + 1);
    Vec ob = b.reset(seed);
    ASSERT_EQ(oa, ob);
    Rng rng(seed);
    for (int k = 0; k < 300; ++k) {
      Vec act(2);
      act << static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1));
      const StepResult ra = a.step(act), rb = b.step(act);
      ASSERT_EQ(ra.obs, rb.obs) << "step " << k;
      ASSERT_EQ(ra.reward, rb.reward);
      ASSERT_EQ(ra.terminated, rb.terminated);
      ASSERT_EQ(a.info().pose.x, b.info().pose.x);
      if (ra.terminated || ra.truncated) break;
    }
  }
}

TEST(WheelchairEnv, DifferentSeedsDifferentEpisodes) {
  auto cfg = config_from("env:\n  world: " + maze() + "\n");
  WheelchairEnv e(cfg);
  const Vec o1 = e.reset(1);
  const Vec o2 = e.reset(2);
  EXPECT_NE(o1, o2);
}

TEST(WheelchairEnv, PilotFollowsTheRouteAndWandererHolds) {
  auto cfg = config_from("env:\n  world: " + maze() +
                         "\n  user: {mix: {wanderer: 0, pilot: 1}}\n");
  WheelchairEnv e(cfg);
  e.reset(5);
  EXPECT_EQ(e.user().kind(), SimulatedUser::Kind::kPilot);
  // The pilot's command points toward its target (positive Omega if the target is to the left).
  const auto p = e.simulation().pose();
  const auto t = e.user().target();
  const double bearing = std::remainder(std::atan2(t.y - p.y, t.x - p.x) - p.theta, 2 * M_PI);
  if (std::abs(bearing) > 0.05) {
    EXPECT_EQ(e.info().omega_user > 0, bearing > 0);
  }

  auto wcfg = config_from("env:\n  world: " + maze() +
                          "\n  user: {mix: {wanderer: 1, pilot: 0}, wanderer: {hold_min: 1.0, "
                          "hold_max: 1.0, stop_probability: 0}}\n");
  WheelchairEnv w(wcfg);
  w.reset(5);
  EXPECT_EQ(w.user().kind(), SimulatedUser::Kind::kWanderer);
  Vec a(2);
  a << -1.f, 0.f;
  const double v0 = w.info().v_user;
  for (int k = 0; k < 9; ++k) {
    w.step(a);
    EXPECT_EQ(w.observation()[21], static_cast<float>(v0)) << k;  // held for 1 s = 10 steps
  }
}

TEST(WheelchairEnv, FaultsInTrainingReachTheObservationButNotTheReward) {
  // env.faults: every beam dropped (the bins read range_max, 1, though the maze has walls in
  // view) and odometry 10 % high (the speed features); the reward's clearance stays the true
  // one, and without the section the observation is the true scan's.
  const std::string base = "env:\n  world: " + maze() + "\n  lidar: {noise_sigma: 0}\n";
  WheelchairEnv clean(config_from(base));
  WheelchairEnv faulty(config_from(
      base + "  faults: {lidar: {dropout: 1}, odometry: {scale_v: 0.1, scale_omega: 0.1}}\n"));
  Vec a(2);
  a << 0.2f, 0.3f;
  Vec oc = clean.reset(3), of = faulty.reset(3);
  for (int k = 0; k < 8; ++k) {
    const StepResult rc = clean.step(a), rf = faulty.step(a);
    oc = rc.obs;
    of = rf.obs;
    EXPECT_EQ(rc.reward, rf.reward) << k;  // the same true motion and clearance
  }
  float nearest = 1;
  for (int g = 0; g < 21; ++g) {
    EXPECT_EQ(of[g], 1.0f) << g;
    nearest = std::min(nearest, oc[g]);
  }
  EXPECT_LT(nearest, 0.9f);  // the true scan sees a wall: the test could fail
  ASSERT_GT(faulty.simulation().v(), 0.1);
  EXPECT_NEAR(of[23], 1.1f * static_cast<float>(faulty.simulation().v()), 1e-5);
  EXPECT_NEAR(oc[23], static_cast<float>(clean.simulation().v()), 1e-6);
  EXPECT_EQ(clean.simulation().v(), faulty.simulation().v());
  try {
    config_from(base + "  faults: {lidar: {dropuot: 0.3}}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml:4: env.faults.lidar.dropuot: unknown key"),
              std::string::npos)
        << e.what();
  }
  try {
    config_from(base + "  faults: {user: {tremor_hz: 4}}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("env.faults.user: unknown key"), std::string::npos)
        << e.what();
  }
}

TEST(WheelchairEnv, ConfigErrorsNameTheKey) {
  try {
    config_from("env:\n  world: " + maze() + "\n  chair: {wheel_radius: -1}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cfg.yaml:3: env.chair.wheel_radius: must be in [0.01, 2], got -1");
  }
  try {
    config_from("env:\n  world: " + maze() + "\n  observation: {history: [3, 2]}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cfg.yaml:3: env.observation.history: lags must be strictly increasing");
  }
  try {
    config_from("env:\n  world: " + maze() + "\n  guard: {horizon: -0.1}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cfg.yaml:3: env.guard.horizon: must be in [0, 10], got -0.1");
  }
  try {
    config_from("env:\n  world: " + maze() + "\n  guard: {margins: 0.1}\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("env.guard.margins: unknown key"), std::string::npos)
        << e.what();
  }
  try {
    config_from("env:\n  world: nowhere.yaml\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cfg.yaml:2: env.world: cannot open world file \"nowhere.yaml\" (looked in . and .)");
  }
}

TEST(WheelchairEnv, WorldMixtureDrawsOneWorldPerEpisodeByWeight) {
  auto cfg = config_from("env:\n  worlds:\n    - {file: " + maze() + ", weight: 1}\n    - {file: " +
                         write_wall_world() + ", weight: 3}\n    - {file: " + maze() +
                         ", weight: 0, overrides: [\"random_boxes.count=[0, 0]\"]}\n");
  ASSERT_EQ(cfg->worlds.size(), 3u);
  EXPECT_EQ(cfg->worlds[2].overrides, std::vector<std::string>{"random_boxes.count=[0, 0]"});
  WheelchairEnv e(cfg);
  int counts[3] = {0, 0, 0};
  for (uint64_t seed = 0; seed < 400; ++seed) {
    e.reset(seed);
    const size_t i = e.world_index();
    ASSERT_LT(i, 3u);
    ++counts[i];
    EXPECT_EQ(e.simulation().world().name, cfg->worlds[i].spec->name);
  }
  EXPECT_EQ(counts[2], 0);  // weight 0: never drawn
  EXPECT_NEAR(counts[1] / 400.0, 0.75, 0.07);
  // The draw is part of the seed: the same seed gives the same world.
  e.reset(17);
  const size_t first = e.world_index();
  e.reset(99);
  e.reset(17);
  EXPECT_EQ(e.world_index(), first);
}

TEST(WheelchairEnv, WorldMixtureErrorsNameTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      config_from(yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("env:\n  world: " + maze() + "\n  worlds: [{file: " + maze() + "}]\n"),
            "cfg.yaml:3: env.worlds: give either world (and world_overrides) or worlds, not both");
  EXPECT_EQ(message("env:\n  worlds: []\n"), "cfg.yaml:2: env.worlds: must list at least one world");
  EXPECT_EQ(message("env:\n  worlds:\n    - {file: nowhere.yaml}\n"),
            "cfg.yaml:3: env.worlds.0.file: cannot open world file \"nowhere.yaml\" (looked in . "
            "and .)");
  EXPECT_NE(message("env:\n  worlds:\n    - {fil: " + maze() + "}\n").find("env.worlds.0"),
            std::string::npos);
  EXPECT_EQ(message("env:\n  worlds:\n    - {file: " + maze() + ", weight: 0}\n"),
            "cfg.yaml:3: env.worlds: the weights must not all be 0");
}

TEST(SimulatedUser, PilotConvergesOntoTheRoute) {
  const std::string path = testing::TempDir() + "/route_world.yaml";
  std::ofstream(path) << "name: route\narena: {width: 14, height: 6}\nstart: {pose: [1, 2.5, 0.3]}\n"
                         "route: [[1, 2], [8, 2], [12, 4]]\n";
  auto cfg = config_from("env:\n  world: " + path +
                         "\n  user: {mix: {wanderer: 0, pilot: 1}, pilot: {speed_min: 0.8, "
                         "speed_max: 0.8}}\n");
  WheelchairEnv e(cfg);
  Vec o = e.reset(2);
  double worst_late = 0;
  for (int k = 0; k < 90; ++k) {  // follow the user exactly
    Vec a(2);
    a << 2 * o[21] - 1, o[22];
    const StepResult r = e.step(a);
    ASSERT_FALSE(r.terminated);
    o = r.obs;
    const auto p = e.simulation().pose();
    if (k > 40 && p.x < 7.5) worst_late = std::max(worst_late, std::abs(p.y - 2));
  }
  EXPECT_LT(worst_late, 0.05);           // on the first segment after the approach
  EXPECT_GT(e.simulation().pose().x, 7.0);  // and moving along it
}
