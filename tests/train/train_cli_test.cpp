// `cdds train` and `cdds export` end to end on configs/smoke.yaml (seconds per run).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <vector>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/deploy/policy.hpp"
#include "cdds/env/wheelchair_env.hpp"
#include "cdds/rl/td3.hpp"
#include "cdds/train/checkpoint.hpp"
#include "cdds/train/run_config.hpp"
#include "support/run_command.hpp"

using namespace cdds;
using test::run_cdds;
namespace fs = std::filesystem;

namespace {
size_t lines_of(const fs::path& p) {
  const std::string s = test::slurp(p);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

// The metrics.csv rows without the columns that measure time (they differ between runs).
std::string metrics_without_timing(const fs::path& p) {
  std::stringstream in(test::slurp(p)), out;
  std::string line;
  while (std::getline(in, line)) {
    // drop the last two columns: updates_per_s, wall_time
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out << line << "\n";
  }
  return out.str();
}

void expect_same_actor(const fs::path& a, const fs::path& b) {
  const deploy::ActorModel ma = deploy::load_actor(a.string());
  const deploy::ActorModel mb = deploy::load_actor(b.string());
  ASSERT_EQ(ma.W.size(), mb.W.size());
  for (size_t i = 0; i < ma.W.size(); ++i) {
    EXPECT_EQ(ma.W[i], mb.W[i]) << "layer " << i;
    EXPECT_EQ(ma.b[i], mb.b[i]) << "layer " << i;
  }
}
}  // namespace

TEST(TrainCli, SmokeRunWritesEveryFile) {
  const fs::path out = test::fresh_dir("train_smoke");
  const auto r = run_cdds("train --config configs/smoke.yaml --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"config.yaml", "metrics.csv", "eval.csv", "summary.json", "checkpoint.h5",
                        "best_actor.h5", "actor.h5"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "snapshots")) << "snapshots are off by default";
  EXPECT_EQ(lines_of(out / "metrics.csv"), 1u + 8u);  // header + 8 episodes
  EXPECT_EQ(lines_of(out / "eval.csv"), 1u + 2u);     // evaluations at episodes 4 and 8
  const std::string header = test::slurp(out / "metrics.csv").substr(0, 200);
  EXPECT_EQ(header.substr(0, header.find('\n')),
            "episode,env_steps,return,length,collision,dev_v,dev_omega,critic_loss,actor_loss,"
            "mean_q,sigma,updates_per_s,wall_time");
  const std::string summary = test::slurp(out / "summary.json");
  for (const char* key : {"\"status\": \"ok\"", "\"objective\":", "\"final_eval\":",
                          "\"collision_rate\":", "\"dev_v\":", "\"git_revision\":"})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  // The build's instruction set, which trained weights depend on, is the one --version names.
  const std::string tag = "\"instruction_set\": \"";
  const size_t at = summary.find(tag);
  ASSERT_NE(at, std::string::npos) << summary;
  const std::string set = summary.substr(at + tag.size(), summary.find('"', at + tag.size()) -
                                                              (at + tag.size()));
  const auto version = run_cdds("--version");
  EXPECT_NE(version.output.find(set.empty() ? "no -march flag" : "built with " + set),
            std::string::npos)
      << version.output << " / " << set;
  // And the commit it names is the source tree's at build time, not at configure time (the
  // tests run right after the build, tools/test.sh):
  // "cdds <version> (<12 hex digits>[-dirty]), ..." (tests/install checks the version).
  const auto head = test::run_command("git -C '" + std::string(CDDS_SOURCE_DIR) +
                                      "' rev-parse --short=12 HEAD");
  const std::string commit = head.exit_code == 0 ? head.output.substr(0, 12) : "unknown";
  EXPECT_EQ(version.output.rfind("cdds ", 0), 0u) << version.output;
  EXPECT_NE(version.output.find(" (" + commit), std::string::npos)
      << version.output << " / " << commit;
  EXPECT_NE(summary.find("\"git_revision\": \"" + commit), std::string::npos) << summary;
  // Without a terminal, progress goes as plain lines.
  EXPECT_NE(r.output.find("100% episode 8 "), std::string::npos) << r.output;
  // An existing run directory is not overwritten.
  const auto again = run_cdds("train --config configs/smoke.yaml --out " + out.string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("already holds files"), std::string::npos) << again.output;
  fs::remove_all(out);
}

TEST(TrainCli, BadConfigsFailWithOneLineAndWriteNothing) {
  const fs::path dir = test::fresh_dir("train_bad");
  fs::create_directories(dir);
  struct Case {
    std::string yaml, expect;
  };
  const std::string world = std::string(CDDS_SOURCE_DIR) + "/worlds/maze_10x10.yaml";
  const std::vector<Case> cases = {
      {"env: {world: " + world + "}\ntrain: {total_episodes: 2}\ntd3: {tua: 0.1}\n",
       "bad.yaml:3: td3.tua: unknown key (did you mean \"td3.tau\"?)"},
      {"env: {world: " + world + "}\ntrain:\n  total_episodes: many\n",
       "bad.yaml:3: train.total_episodes: expected an integer, got \"many\""},
      {"env: {world: " + world + "}\ntrain: {total_episodes: 2}\nnetworks:\n  preset: huge\n",
       "bad.yaml:4: networks.preset: must be one of paper, small, got \"huge\""},
      {"env: {world: /nonexistent/w.yaml}\ntrain: {total_episodes: 2}\n", "/nonexistent/w.yaml"},
      {"env: {world: " + world + "}\ntrain: {total_episodes: 2\n", "bad.yaml:"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "bad.yaml") << c.yaml;
    const fs::path out = dir / "run";
    const auto r = test::run_command("cd '" + dir.string() + "' && '" + CDDS_BINARY +
                                     "' train --config bad.yaml --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "run directory written for " << c.yaml;
  }
  const auto r = run_cdds("train --config configs/smoke.yaml --set td3.tau=7 --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set td3.tau: must be in [0, 1], got 7"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
  fs::remove_all(dir);
}

TEST(TrainCli, SetOverridesReachTheRun) {
  const fs::path out = test::fresh_dir("train_set");
  const auto r = run_cdds("train --config configs/smoke.yaml --set train.total_episodes=3 "
                      "--set evaluation.every=0 --seed 9 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines_of(out / "metrics.csv"), 1u + 3u);
  EXPECT_EQ(lines_of(out / "eval.csv"), 1u);
  const std::string cfg = test::slurp(out / "config.yaml");
  EXPECT_NE(cfg.find("seed: 9"), std::string::npos) << cfg;
  EXPECT_NE(cfg.find("total_episodes: 3"), std::string::npos) << cfg;
  fs::remove_all(out);
}

TEST(TrainCli, InterruptedAndResumedRunIsBitIdentical) {
  const fs::path full = test::fresh_dir("train_full"), part = test::fresh_dir("train_part");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --out " + full.string()).exit_code, 0);
  const auto stop = run_cdds("train --config configs/smoke.yaml --stop-after 3 --out " + part.string());
  ASSERT_EQ(stop.exit_code, 130) << stop.output;
  EXPECT_NE(test::slurp(part / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  EXPECT_EQ(train::read_checkpoint_header((part / "checkpoint.h5").string()).episodes, 3)
      << "the stop writes its own checkpoint at the round boundary";
  const auto resume = run_cdds("train --resume " + part.string());
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  expect_same_actor(full / "actor.h5", part / "actor.h5");
  expect_same_actor(full / "best_actor.h5", part / "best_actor.h5");
  EXPECT_EQ(metrics_without_timing(full / "metrics.csv"), metrics_without_timing(part / "metrics.csv"));
  // Resuming a finished run, or with a new config, is refused.
  EXPECT_EQ(run_cdds("train --resume " + part.string() + " --set td3.tau=0.1").exit_code, 2);
  fs::remove_all(full);
  fs::remove_all(part);
}

// Training worlds may hold people (issue 34): a run among them is bit-identical across a resume.
TEST(TrainCli, ARunAmongPeopleResumesBitIdentical) {
  const fs::path full = test::fresh_dir("train_people_full"), part = test::fresh_dir("train_people_part");
  const std::string world = " --set env.world=../worlds/people/lobby_ignore.yaml";
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml" + world + " --out " + full.string()).exit_code, 0);
  const auto stop = run_cdds("train --config configs/smoke.yaml" + world + " --stop-after 3 --out " +
                             part.string());
  ASSERT_EQ(stop.exit_code, 130) << stop.output;
  const auto resume = run_cdds("train --resume " + part.string());
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  expect_same_actor(full / "actor.h5", part / "actor.h5");
  EXPECT_EQ(metrics_without_timing(full / "metrics.csv"), metrics_without_timing(part / "metrics.csv"));
  fs::remove_all(full);
  fs::remove_all(part);
}

// The env steps of the snapshots in <run>/snapshots, from their names, in order.
std::vector<long long> snapshot_steps(const fs::path& run) {
  std::vector<long long> steps;
  for (const auto& e : fs::directory_iterator(run / "snapshots")) {
    long long s = -1;
    EXPECT_EQ(std::sscanf(e.path().filename().c_str(), "actor_%lld.h5", &s), 1) << e.path();
    steps.push_back(s);
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

TEST(TrainCli, SnapshotsAreWrittenPastEachMultipleAndSurviveAResume) {
  const fs::path full = test::fresh_dir("train_snap_full"), part = test::fresh_dir("train_snap_part");
  const std::string set = " --set checkpoint.snapshot_every=60";
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --out " + full.string() + set).exit_code, 0);
  // Expected: the first episode end at or past each multiple of 60 env steps (metrics.csv).
  std::vector<long long> expected;
  {
    std::stringstream in(test::slurp(full / "metrics.csv"));
    std::string line;
    std::getline(in, line);
    long long before = 0;
    while (std::getline(in, line)) {
      const long long steps = std::stoll(line.substr(line.find(',') + 1));
      if (before / 60 != steps / 60) expected.push_back(steps);
      before = steps;
    }
  }
  ASSERT_GE(expected.size(), 2u);
  EXPECT_EQ(snapshot_steps(full), expected);
  for (long long s : expected) {
    char name[40];
    std::snprintf(name, sizeof name, "actor_%09lld.h5", s);
    EXPECT_NO_THROW(deploy::load_actor((full / "snapshots" / name).string())) << name;
  }
  // Interrupted, with a stray snapshot past its checkpoint (as a killed run leaves), then resumed:
  // the same snapshots, weight for weight, and the stray one gone.
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --stop-after 3 --out " + part.string() + set)
                .exit_code, 130);
  fs::copy_file(full / "actor.h5", part / "snapshots" / "actor_999999999.h5");
  ASSERT_EQ(run_cdds("train --resume " + part.string()).exit_code, 0);
  EXPECT_EQ(snapshot_steps(part), expected);
  for (const auto& e : fs::directory_iterator(full / "snapshots"))
    expect_same_actor(e.path(), part / "snapshots" / e.path().filename());
  fs::remove_all(full);
  fs::remove_all(part);
}

TEST(TrainCli, ExportAveragesTheLastSnapshotsWeightForWeight) {
  const fs::path run = test::fresh_dir("export_average");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set checkpoint.snapshot_every=40 --out " +
                     run.string()).exit_code, 0);
  const std::vector<long long> steps = snapshot_steps(run);
  ASSERT_GE(steps.size(), 3u);
  const auto snapshot = [&](size_t i) {
    char name[40];
    std::snprintf(name, sizeof name, "actor_%09lld.h5", steps[i]);
    return deploy::load_actor((run / "snapshots" / name).string());
  };
  const size_t n = steps.size();
  const deploy::ActorModel a = snapshot(n - 2), b = snapshot(n - 1), c = snapshot(n - 3);
  const fs::path two = run / "two.h5", three = run / "three.h5";
  auto r = run_cdds("export --run " + run.string() + " --which average --last 2 --out " +
                    two.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the mean of the last 2 snapshots"), std::string::npos) << r.output;
  ASSERT_EQ(run_cdds("export --run " + run.string() + " --which average --last 3 --out " +
                     three.string()).exit_code, 0);
  const deploy::ActorModel m2 = deploy::load_actor(two.string());
  const deploy::ActorModel m3 = deploy::load_actor(three.string());
  ASSERT_EQ(m2.W.size(), b.W.size());
  bool differs_from_last = false;
  for (size_t i = 0; i < m2.W.size(); ++i) {
    const Eigen::MatrixXd w2 = (a.W[i].cast<double>() + b.W[i].cast<double>()) / 2.0;
    EXPECT_EQ(m2.W[i], w2.cast<float>()) << "layer " << i;
    EXPECT_EQ(m2.b[i], ((a.b[i].cast<double>() + b.b[i].cast<double>()) / 2.0).cast<float>());
    const Eigen::MatrixXd w3 =
        (c.W[i].cast<double>() + a.W[i].cast<double>() + b.W[i].cast<double>()) / 3.0;
    EXPECT_EQ(m3.W[i], w3.cast<float>()) << "layer " << i;
    differs_from_last = differs_from_last || m2.W[i] != b.W[i];
  }
  EXPECT_TRUE(differs_from_last);
  // The last snapshot's metadata; deployment overrides still apply.
  EXPECT_EQ(m2.meta.config_hash, b.meta.config_hash);
  EXPECT_EQ(m2.meta.guard.horizon, b.meta.guard.horizon);
  ASSERT_EQ(run_cdds("export --run " + run.string() + " --which average --last 2 --guard off --out " +
                     two.string()).exit_code, 0);
  EXPECT_EQ(deploy::load_actor(two.string()).meta.guard.horizon, 0.0);
  // More snapshots than the run has, none, or --last without average: exit 2, nothing written.
  const fs::path bad_out = run / "bad.h5";
  for (const std::string& bad :
       {"--which average --last " + std::to_string(n + 1), std::string("--which average --last 0"),
        std::string("--which latest --last 2"), std::string("--which average --last x")}) {
    r = run_cdds("export --run " + run.string() + " " + bad + " --out " + bad_out.string());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--last"), std::string::npos) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(bad_out)) << bad;
  }
  // An actor of other layers among the snapshots (the shipped one, 128 x 128): named, no output.
  fs::copy_file(std::string(CDDS_SOURCE_DIR) + "/policies/cdds_default.h5",
                run / "snapshots" / "actor_999999999.h5");
  r = run_cdds("export --run " + run.string() + " --which average --last 2 --out " +
               bad_out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("actor_999999999.h5: its layers differ"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad_out));
  fs::remove_all(run / "snapshots");
  r = run_cdds("export --run " + run.string() + " --which average --out " + bad_out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("snapshots/ holds 0"), std::string::npos) << r.output;
  fs::remove_all(run);
}

TEST(TrainCli, SigintWritesACheckpointAndExitsCleanly) {
  const fs::path out = test::fresh_dir("train_sigint");
  const std::string cmd = "cd '" + std::string(CDDS_SOURCE_DIR) + "' && exec '" + CDDS_BINARY +
                          "' train --config configs/smoke.yaml --set train.total_episodes=1000000 "
                          "--set checkpoint.every=0 --set evaluation.every=0 --out " + out.string() +
                          " > " + (out.string() + ".log") + " 2>&1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until training has written some episodes, then interrupt.
  for (int i = 0; i < 200 && lines_of(out / "metrics.csv") < 5; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << test::slurp(out.string() + ".log");
  EXPECT_EQ(WEXITSTATUS(status), 130) << test::slurp(out.string() + ".log");
  const auto header = train::read_checkpoint_header((out / "checkpoint.h5").string());
  EXPECT_GE(header.episodes, 4);
  EXPECT_EQ(lines_of(out / "metrics.csv"), 1u + static_cast<size_t>(header.episodes));
  EXPECT_NE(test::slurp(out / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(TrainCli, CorruptCheckpointIsAClearError) {
  const fs::path out = test::fresh_dir("train_corrupt");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --stop-after 2 --out " + out.string()).exit_code, 130);
  const std::string bytes = test::slurp(out / "checkpoint.h5");
  std::ofstream(out / "checkpoint.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  const auto r = run_cdds("train --resume " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.h5"), std::string::npos) << r.output;
  const auto e = run_cdds("export --run " + out.string() + " --which latest --out " + (out / "a.h5").string());
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_EQ(run_cdds("train --resume /nonexistent/run").exit_code, 2);
  fs::remove_all(out);
}

TEST(TrainCli, ExportedActorMatchesTheTrainingSideActor) {
  const fs::path out = test::fresh_dir("train_export");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --out " + out.string()).exit_code, 0);
  const auto e = run_cdds("export --run " + out.string() + " --which latest --out " + (out / "exported.h5").string());
  ASSERT_EQ(e.exit_code, 0) << e.output;

  // The training side: the actor restored from the run's checkpoint.
  const train::RunConfig cfg = train::load_run_config((out / "config.yaml").string(), {});
  rl::Td3 td3(cfg.td3, cfg.networks, cfg.obs_dim, cfg.act_dim, 0);
  train::load_checkpoint((out / "checkpoint.h5").string(), [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { td3.visit(v); });
  });
  deploy::Policy policy = deploy::Policy::load((out / "exported.h5").string());
  EXPECT_EQ(policy.meta().config_hash, cfg.hash);
  EXPECT_EQ(policy.meta().lidar_beams, 90);
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXf obs(cfg.obs_dim);
    for (int i = 0; i < cfg.obs_dim; ++i) obs[i] = static_cast<float>(rng.uniform(-1, 1));
    const Eigen::VectorXf a = td3.act(obs), b = policy.actor_output(obs);
    ASSERT_EQ(a.size(), b.size());
    for (int i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6);
  }
  const auto best = run_cdds("export --run " + out.string() + " --out " + (out / "best.h5").string());
  EXPECT_EQ(best.exit_code, 0) << best.output;
  expect_same_actor(out / "best.h5", out / "best_actor.h5");
  fs::remove_all(out);
}

// Drives episodes of the run in `out` with the training-side actor in the env and with the
// exported Policy side by side, checking that both give the same commands for up to `steps`
// steps; returns how many of the Policy's commands its guard changed.
int expect_drives_as_in_training(const fs::path& out, int steps_max) {
  const train::RunConfig cfg = train::load_run_config((out / "config.yaml").string(), {});
  rl::Td3 td3(cfg.td3, cfg.networks, cfg.obs_dim, cfg.act_dim, 0);
  train::load_checkpoint((out / "checkpoint.h5").string(), [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { td3.visit(v); });
  });
  deploy::Policy policy = deploy::Policy::load((out / "actor.h5").string());
  env::WheelchairEnv e(cfg.wheelchair);
  int guarded = 0;
  for (uint64_t seed : {1u, 2u}) {
    Eigen::VectorXf obs = e.reset(seed);
    policy.reset();
    int steps = 0;
    for (; steps < steps_max; ++steps) {
      const auto& sim = e.simulation();
      const deploy::Command c =
          policy.act_scan(sim.scan().data(), static_cast<int>(sim.scan().size()), obs[21], obs[22],
                          sim.v(), sim.omega());
      guarded += policy.guarded();
      const env::StepResult r = e.step(td3.act(obs));
      EXPECT_NEAR(e.info().v_cmd, c.v_ref, 1e-5) << "seed " << seed << " step " << steps;
      EXPECT_NEAR(e.info().omega_cmd, c.omega_ref, 1e-5) << "seed " << seed << " step " << steps;
      if (std::abs(e.info().v_cmd - c.v_ref) > 1e-5) return guarded;  // one report is enough
      if (r.terminated || r.truncated) break;
      obs = r.obs;
    }
    EXPECT_GT(steps, 5) << "the episode must outlast the longest lag";
  }
  return guarded;
}

// With observation history, the deployed Policy must keep the same lagged bins as the env did in
// training: an episode driven by the training-side actor and by the exported Policy side by side
// gives the same commands at every step (a history mismatch shows after the first lag).
TEST(TrainCli, ExportedActorWithHistoryDrivesAsInTraining) {
  const fs::path out = test::fresh_dir("train_history");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set env.observation.history=[2,5] --out " +
                     out.string()).exit_code, 0);
  deploy::Policy policy = deploy::Policy::load((out / "actor.h5").string());
  EXPECT_EQ(policy.meta().obs_history, (std::vector<int>{2, 5}));
  EXPECT_EQ(policy.meta().obs_layout, "lidar_bins[21],v_user,omega_user,v_chair,omega_chair,"
                                      "lidar_bins_lag2[21],lidar_bins_lag5[21]");
  expect_drives_as_in_training(out, 30);
  fs::remove_all(out);
}

// Trained with the footprint guard (env.guard), the exported Policy guards as the env did: its
// odometry, memory and choice of command match step for step.
TEST(TrainCli, ExportedActorWithGuardDrivesAsInTraining) {
  const fs::path out = test::fresh_dir("train_guard");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set env.guard.margin=0.1 --out " +
                     out.string()).exit_code, 0);
  const deploy::PolicyMeta m = deploy::load_actor((out / "actor.h5").string()).meta;
  EXPECT_DOUBLE_EQ(m.guard.horizon, 0.1);  // the section's default
  EXPECT_DOUBLE_EQ(m.guard.margin, 0.1);
  EXPECT_GT(expect_drives_as_in_training(out, 300), 0) << "the guard must act in these episodes";
  fs::remove_all(out);
}

TEST(TrainCli, DivergenceStopsTheRunAndKeepsTheLastGoodCheckpoint) {
  // Adam without its epsilon divides 0 by 0 for any weight whose gradient is still zero (dead
  // ReLU units): the weights turn NaN at the first update, in episode 3 of the smoke run.
  const fs::path out = test::fresh_dir("train_diverge");
  const auto r = run_cdds("train --config configs/smoke.yaml --set td3.adam_eps=0 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("training diverged"), std::string::npos) << r.output;
  EXPECT_NE(test::slurp(out / "summary.json").find("\"status\": \"diverged\""), std::string::npos);
  // The checkpoint is the one from before the divergence, and it is finite.
  const train::RunConfig cfg = train::load_run_config((out / "config.yaml").string(), {});
  rl::Td3 td3(cfg.td3, cfg.networks, cfg.obs_dim, cfg.act_dim, 0);
  train::load_checkpoint((out / "checkpoint.h5").string(), [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { td3.visit(v); });
  });
  EXPECT_TRUE(td3.actor().params().allFinite());
  EXPECT_EQ(train::read_checkpoint_header((out / "checkpoint.h5").string()).episodes, 2);
  fs::remove_all(out);
}

TEST(TrainCli, SeveralEnvironmentsFeedOneRun) {
  const fs::path out = test::fresh_dir("train_envs");
  const auto r = run_cdds("train --config configs/smoke.yaml --envs 2 --threads 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(test::slurp(out / "config.yaml").find("envs: 2"), std::string::npos);
  EXPECT_EQ(lines_of(out / "metrics.csv"), 1u + 8u);  // 4 rounds of 2 episodes
  EXPECT_NE(r.output.find("2 env(s), 2 thread(s)"), std::string::npos) << r.output;
  fs::remove_all(out);
}

TEST(TrainCli, ExportCarriesTheOutputFilter) {
  const fs::path out = test::fresh_dir("train_filter");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set env.output_filter=0.5 "
                     "--set train.total_episodes=2 --out " + out.string())
                .exit_code,
            0);
  EXPECT_DOUBLE_EQ(deploy::load_actor((out / "actor.h5").string()).meta.output_filter_alpha, 0.5);
  EXPECT_DOUBLE_EQ(deploy::load_actor((out / "best_actor.h5").string()).meta.output_filter_alpha, 0.5);
  fs::remove_all(out);
}

TEST(TrainCli, DeploySectionSetsTheExportedPostProcessingAndNotTheTraining) {
  const fs::path plain = test::fresh_dir("train_deploy_plain"), out = test::fresh_dir("train_deploy");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set train.total_episodes=4 --out " +
                     plain.string())
                .exit_code,
            0);
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set train.total_episodes=4 "
                     "--set deploy.output_filter=0.6 --set deploy.output_filter_fade_range=1 "
                     "--set deploy.arbitration.free_range=1.2 --out " + out.string())
                .exit_code,
            0);
  // The same training: every metrics.csv column but the wall-clock ones is identical.
  auto learning_columns = [](const fs::path& csv) {
    std::stringstream in(test::slurp(csv));
    std::string line, kept;
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      std::string f;
      for (int i = 0; i < 11 && std::getline(fields, f, ','); ++i) kept += f + ",";
      kept += "\n";
    }
    return kept;
  };
  EXPECT_EQ(learning_columns(plain / "metrics.csv"), learning_columns(out / "metrics.csv"));
  for (const char* file : {"actor.h5", "best_actor.h5"}) {
    const deploy::PolicyMeta m = deploy::load_actor((out / file).string()).meta;
    EXPECT_DOUBLE_EQ(m.output_filter_alpha, 0.6) << file;
    EXPECT_DOUBLE_EQ(m.output_filter_fade_range, 1.0) << file;
    EXPECT_DOUBLE_EQ(m.arbitration_full_range, 0.8) << file;
    EXPECT_DOUBLE_EQ(m.arbitration_free_range, 1.2) << file;
  }
  const auto e = run_cdds("export --run " + out.string() + " --which latest --out " +
                          (out / "e.h5").string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_DOUBLE_EQ(deploy::load_actor((out / "e.h5").string()).meta.output_filter_alpha, 0.6);
  fs::remove_all(plain);
  fs::remove_all(out);
}

TEST(TrainCli, ExportCarriesTheArbitration) {
  const fs::path out = test::fresh_dir("train_arbitration");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set env.arbitration.free_range=1.4 "
                     "--set train.total_episodes=2 --out " + out.string())
                .exit_code,
            0);
  const deploy::PolicyMeta m = deploy::load_actor((out / "actor.h5").string()).meta;
  EXPECT_DOUBLE_EQ(m.arbitration_free_range, 1.4);
  EXPECT_DOUBLE_EQ(m.arbitration_full_range, 0.8);  // the default
  // Export may set the filter and the arbitration of the deployed actor instead.
  const fs::path a = out / "a.h5", b = out / "b.h5", c = out / "c.h5";
  auto r = run_cdds("export --run " + out.string() + " --which latest --out " + a.string() +
                    " --arbitration off --output-filter 0.25:0.6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  deploy::ActorModel exported = deploy::load_actor(a.string());
  EXPECT_DOUBLE_EQ(exported.meta.arbitration_free_range, 0.0);
  EXPECT_DOUBLE_EQ(exported.meta.output_filter_alpha, 0.25);
  EXPECT_DOUBLE_EQ(exported.meta.output_filter_fade_range, 0.6);
  r = run_cdds("export --run " + out.string() + " --out " + b.string() + " --arbitration 0.5:1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  exported = deploy::load_actor(b.string());
  EXPECT_DOUBLE_EQ(exported.meta.arbitration_full_range, 0.5);
  EXPECT_DOUBLE_EQ(exported.meta.arbitration_free_range, 1.0);
  EXPECT_DOUBLE_EQ(exported.meta.output_filter_alpha, 0.0);  // as trained
  // And a footprint guard, with the chair it models taken from the config.
  r = run_cdds("export --run " + out.string() + " --out " + b.string() + " --guard 0.2:0.04");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  exported = deploy::load_actor(b.string());
  EXPECT_DOUBLE_EQ(exported.meta.guard.horizon, 0.2);
  EXPECT_DOUBLE_EQ(exported.meta.guard.margin, 0.04);
  EXPECT_DOUBLE_EQ(exported.meta.guard.memory, 2.0);  // the default
  EXPECT_DOUBLE_EQ(exported.meta.chair.length, 1.1);
  EXPECT_DOUBLE_EQ(exported.meta.chair.half_track, 0.325);
  r = run_cdds("export --run " + out.string() + " --out " + b.string() + " --guard 0.1:0.03:1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_DOUBLE_EQ(deploy::load_actor(b.string()).meta.guard.memory, 1.0);
  EXPECT_DOUBLE_EQ(deploy::load_actor(b.string()).meta.guard.backup_after, 0.0);  // none
  // The guard's back-up, with the guard or on its own.
  r = run_cdds("export --run " + out.string() + " --out " + b.string() +
               " --guard 0.1:0.03 --backup 0.3:0.3:0.25");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  exported = deploy::load_actor(b.string());
  EXPECT_DOUBLE_EQ(exported.meta.guard.horizon, 0.1);
  EXPECT_DOUBLE_EQ(exported.meta.guard.backup_after, 0.3);
  EXPECT_DOUBLE_EQ(exported.meta.guard.backup_distance, 0.3);
  EXPECT_DOUBLE_EQ(exported.meta.guard.backup_speed, 0.25);
  r = run_cdds("export --actor " + b.string() + " --out " + b.string() + " --backup off");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  exported = deploy::load_actor(b.string());
  EXPECT_DOUBLE_EQ(exported.meta.guard.horizon, 0.1);  // the guard stays
  EXPECT_DOUBLE_EQ(exported.meta.guard.backup_after, 0.0);
  EXPECT_FALSE(exported.meta.guard.seen_only);
  // The guard's seen-space check, on an exported actor and off again.
  r = run_cdds("export --actor " + b.string() + " --out " + b.string() + " --seen-only 0.4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  exported = deploy::load_actor(b.string());
  EXPECT_TRUE(exported.meta.guard.seen_only);
  EXPECT_DOUBLE_EQ(exported.meta.guard.start_free, 0.4);
  EXPECT_DOUBLE_EQ(exported.meta.guard.horizon, 0.1);  // the guard stays
  r = run_cdds("export --actor " + b.string() + " --out " + b.string() + " --seen-only off");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(deploy::load_actor(b.string()).meta.guard.seen_only);
  for (const char* bad : {"--arbitration 1:0.5", "--arbitration 1", "--output-filter 1",
                          "--output-filter 0.5:-1", "--output-filter 0.5:x", "--guard 0:0.05",
                          "--guard 0.3", "--guard 0.3:2", "--guard 0.3:0.05:99",
                          "--guard 0.3:0.05:x", "--backup 0.3", "--backup 0:0.3:0.2",
                          "--backup 0.3:3:0.2", "--backup 0.3:0.3:0", "--backup 0.3:0.3:x",
                          "--seen-only 3", "--seen-only -1", "--seen-only x",
                          "--guard off --seen-only 0.6"}) {
    r = run_cdds("export --run " + out.string() + " --out " + c.string() + " " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find(std::string(bad).substr(0, std::string(bad).find(' '))),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(c)) << bad;
  }
  fs::remove_all(out);
}

// --onnx from a run: the ONNX file names the content_sha256 of the actor.h5 its weights are in
// (the --out file written beside it); an actor no file holds yet needs --out.
TEST(TrainCli, ExportOnnxNamesTheActorFileItCameFrom) {
  const fs::path out = test::fresh_dir("train_onnx");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set train.total_episodes=2 --out " +
                     out.string())
                .exit_code,
            0);
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  auto r = run_cdds("export --run " + out.string() + " --which latest --onnx " +
                    (out / "x.onnx").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is in no actor.h5 yet"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "x.onnx"));
  r = run_cdds("export --run " + out.string() + " --which latest --out " +
               (out / "a.h5").string() + " --onnx " + (out / "a.onnx").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string sha = deploy::load_actor((out / "a.h5").string()).content_sha256;
  ASSERT_EQ(sha.size(), 64u);
  EXPECT_NE(slurp(out / "a.onnx").find(sha), std::string::npos);
  // --actor alone: the source file's checksum.
  r = run_cdds("export --actor " + (out / "actor.h5").string() + " --onnx " +
               (out / "b.onnx").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string source_sha = deploy::load_actor((out / "actor.h5").string()).content_sha256;
  EXPECT_NE(slurp(out / "b.onnx").find(source_sha), std::string::npos);
  fs::remove_all(out);
}

TEST(TrainCli, ExportReExportsAnActorWithOtherDeploymentSettings) {
  // The shipped policy, without its run: the deployment settings change, the weights do not.
  const fs::path out = test::fresh_dir("export_actor");
  fs::create_directories(out);
  const fs::path a = out / "a.h5", b = out / "b.h5";
  auto r = run_cdds("export --actor policies/cdds_default.h5 --arbitration 0:1.5 --guard off "
                    "--out " + a.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const deploy::ActorModel shipped = deploy::load_actor(std::string(CDDS_SOURCE_DIR) +
                                                        "/policies/cdds_default.h5");
  deploy::ActorModel again = deploy::load_actor(a.string());
  EXPECT_DOUBLE_EQ(again.meta.arbitration_full_range, 0.0);
  EXPECT_DOUBLE_EQ(again.meta.arbitration_free_range, 1.5);
  EXPECT_EQ(again.meta.guard.horizon, 0.0);
  EXPECT_EQ(again.meta.output_filter_alpha, shipped.meta.output_filter_alpha);  // not given
  ASSERT_EQ(again.W.size(), shipped.W.size());
  for (size_t i = 0; i < again.W.size(); ++i) {
    EXPECT_EQ(again.W[i], shipped.W[i]);
    EXPECT_EQ(again.b[i], shipped.b[i]);
  }
  // Its own output again, in place.
  r = run_cdds("export --actor " + a.string() + " --guard 0.1:0.03 --out " + a.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  again = deploy::load_actor(a.string());
  EXPECT_DOUBLE_EQ(again.meta.guard.horizon, 0.1);
  EXPECT_DOUBLE_EQ(again.meta.arbitration_full_range, 0.0);
  // One source, and --which only with a run; a bad setting writes nothing.
  for (const std::string& bad :
       {std::string("--out ") + b.string(),
        "--actor " + a.string() + " --run " + out.string() + " --out " + b.string(),
        "--actor " + a.string() + " --which latest --out " + b.string(),
        "--actor " + a.string() + " --arbitration 2:1 --out " + b.string(),
        "--actor " + (out / "missing.h5").string() + " --out " + b.string()}) {
    r = run_cdds("export " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(b)) << bad;
  }
  fs::remove_all(out);
}

// (env_steps, best) of every eval.csv row, in order.
std::vector<std::pair<long, std::string>> best_column(const fs::path& eval_csv) {
  std::stringstream in(test::slurp(eval_csv));
  std::string line;
  std::getline(in, line);  // header: episode, env_steps, ..., best
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "best");
  std::vector<std::pair<long, std::string>> rows;
  while (std::getline(in, line)) {
    const size_t a = line.find(',') + 1;
    rows.emplace_back(std::stol(line.substr(a, line.find(',', a) - a)),
                      line.substr(line.rfind(',') + 1));
  }
  return rows;
}

TEST(TrainCli, BestActorIsNeverTheUntrainedActor) {
  // Evaluations every episode; no update before 100 steps. The evaluations before it are
  // written but cannot be best; the first one after it is.
  const fs::path out = test::fresh_dir("train_best_untrained");
  const auto r = run_cdds("train --config configs/smoke.yaml --set evaluation.every=1 "
                          "--set train.warmup=100 --set train.total_episodes=12 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = best_column(out / "eval.csv");
  ASSERT_EQ(rows.size(), 12u);
  size_t untrained = 0;
  while (untrained < rows.size() && rows[untrained].first < 100) ++untrained;
  ASSERT_GE(untrained, 2u);
  ASSERT_LT(untrained, rows.size());
  for (size_t i = 0; i < untrained; ++i) EXPECT_EQ(rows[i].second, "0") << "row " << i;
  EXPECT_EQ(rows[untrained].second, "1");
  fs::remove_all(out);

  // No update at all: no evaluation is best and best_actor.h5 is the final actor.
  const fs::path none = test::fresh_dir("train_best_none");
  ASSERT_EQ(run_cdds("train --config configs/smoke.yaml --set evaluation.every=1 "
                     "--set train.warmup=4000 --out " + none.string()).exit_code, 0);
  for (const auto& row : best_column(none / "eval.csv")) EXPECT_EQ(row.second, "0");
  expect_same_actor(none / "best_actor.h5", none / "actor.h5");
  fs::remove_all(none);
}
