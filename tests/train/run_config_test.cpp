#include "cdds/train/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cdds/core/error.hpp"

using namespace cdds;

namespace {
std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    io::YamlDoc doc = io::YamlDoc::from_string(yaml, "cfg.yaml");
    for (const auto& o : overrides) doc.apply_override(o);
    train::parse_run_config(doc, CDDS_SOURCE_DIR);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
const std::string kBase = "env: {world: worlds/maze_10x10.yaml}\ntrain: {total_episodes: 3}\n";
}  // namespace

TEST(RunConfig, EveryShippedConfigParses) {
  for (const char* name : {"smoke", "pendulum", "default", "corridors", "open_room", "paper", "doors"}) {
    const std::string path = std::string(CDDS_SOURCE_DIR) + "/configs/" + name + ".yaml";
    EXPECT_NO_THROW(train::load_run_config(path, {})) << name;
  }
}

TEST(RunConfig, UnknownKeysWrongTypesAndRangesNameFileLineAndKey) {
  EXPECT_EQ(error_of(kBase + "td3: {tua: 0.1}\n"),
            "cfg.yaml:3: td3.tua: unknown key (did you mean \"td3.tau\"?)");
  EXPECT_EQ(error_of(kBase + "td3:\n  gamma: high\n"),
            "cfg.yaml:4: td3.gamma: expected a number, got \"high\"");
  EXPECT_EQ(error_of(kBase + "td3:\n  tau: 2\n"), "cfg.yaml:4: td3.tau: must be in [0, 1], got 2");
  EXPECT_EQ(error_of(kBase + "evaluaton: {every: 3}\n"),
            "cfg.yaml:3: evaluaton: unknown key (did you mean \"evaluation\"?)");
  EXPECT_NE(error_of("env: {world: worlds/nope.yaml}\ntrain: {total_episodes: 3}\n").find("nope.yaml"),
            std::string::npos);
  EXPECT_NE(error_of("env: {world: worlds/maze_10x10.yaml}\ntrain: {total_steps: 0}\n")
                .find("a run needs an end"),
            std::string::npos);
}

TEST(RunConfig, DeploySectionDefaultsToTheEnvAndIsValidated) {
  auto parse = [](const std::string& yaml) {
    return train::parse_run_config(io::YamlDoc::from_string(yaml, "cfg.yaml"), CDDS_SOURCE_DIR);
  };
  train::RunConfig c = parse(kBase);
  EXPECT_FALSE(c.deploy.output_filter || c.deploy.output_filter_fade_range || c.deploy.arbitration);
  c = parse(kBase + "deploy: {output_filter: 0.7, arbitration: {full_range: 0.5}}\n");
  EXPECT_DOUBLE_EQ(c.deploy.output_filter.value_or(-1), 0.7);
  EXPECT_FALSE(c.deploy.output_filter_fade_range);
  ASSERT_TRUE(c.deploy.arbitration);
  EXPECT_DOUBLE_EQ(c.deploy.arbitration->first, 0.5);
  EXPECT_DOUBLE_EQ(c.deploy.arbitration->second, 1.5);  // the default free_range
  EXPECT_EQ(error_of(kBase + "deploy: {output_filter: 1}\n"),
            "cfg.yaml:3: deploy.output_filter: must be in [0, 0.99], got 1");
  EXPECT_NE(error_of(kBase + "deploy:\n  arbitration: {full_range: 2}\n")
                .find("cfg.yaml:4: deploy.arbitration.full_range: must be below free_range"),
            std::string::npos)
      << error_of(kBase + "deploy:\n  arbitration: {full_range: 2}\n");
  EXPECT_NE(error_of(kBase + "deploy: {filter: 0.5}\n").find("deploy.filter: unknown key"),
            std::string::npos);
  EXPECT_FALSE(c.deploy.guard);
  c = parse(kBase + "deploy: {guard: {margin: 0.04}}\n");
  ASSERT_TRUE(c.deploy.guard);
  EXPECT_DOUBLE_EQ(c.deploy.guard->horizon, 0.1);  // the section's defaults
  EXPECT_DOUBLE_EQ(c.deploy.guard->margin, 0.04);
  EXPECT_DOUBLE_EQ(c.deploy.guard->memory, 2.0);
  EXPECT_EQ(error_of(kBase + "deploy: {guard: {memory: -1}}\n"),
            "cfg.yaml:3: deploy.guard.memory: must be in [0, 20], got -1");
  EXPECT_DOUBLE_EQ(c.deploy.guard->backup_after, 0.0);  // no back-up unless asked
  c = parse(kBase + "deploy: {guard: {backup_after: 0.3, backup_speed: 0.25}}\n");
  EXPECT_DOUBLE_EQ(c.deploy.guard->backup_after, 0.3);
  EXPECT_DOUBLE_EQ(c.deploy.guard->backup_distance, 0.3);  // the default
  EXPECT_DOUBLE_EQ(c.deploy.guard->backup_speed, 0.25);
  EXPECT_EQ(error_of(kBase + "deploy: {guard: {backup_distance: 5}}\n"),
            "cfg.yaml:3: deploy.guard.backup_distance: must be in [0, 2], got 5");
  EXPECT_EQ(error_of(kBase + "deploy: {guard: {backup_after: 0.3, backup_speed: 0.5}}\n"),
            "cfg.yaml:3: deploy.guard.backup_speed: must be at most the chair's reverse limit, "
            "min(chair.v_max, chair.v_reverse) = 0.3 m/s, got 0.5");
  EXPECT_FALSE(c.deploy.guard->seen_only);  // off unless asked
  c = parse(kBase + "deploy: {guard: {seen_only: true, start_free: 0.4}}\n");
  EXPECT_TRUE(c.deploy.guard->seen_only);
  EXPECT_DOUBLE_EQ(c.deploy.guard->start_free, 0.4);
  EXPECT_EQ(error_of(kBase + "deploy: {guard: {start_free: 3}}\n"),
            "cfg.yaml:3: deploy.guard.start_free: must be in [0, 2], got 3");
  EXPECT_NE(error_of(kBase + "deploy: {guard: {seen_only: maybe}}\n").find("deploy.guard.seen_only"),
            std::string::npos);
}

TEST(RunConfig, OverridesAreValidatedTheSameWay) {
  EXPECT_EQ(error_of(kBase, {"td3.tau=5"}), "--set td3.tau: must be in [0, 1], got 5");
  EXPECT_EQ(error_of(kBase, {"train.shedule=per_step"}),
            "--set train.shedule: unknown key (did you mean \"train.schedule\"?)");
  io::YamlDoc doc = io::YamlDoc::from_string("env: {type: wheelchair}\ntrain: {total_episodes: 3}\n", "cfg.yaml");
  doc.apply_override("td3.tau=0.01");
  doc.apply_override("env.type=pendulum");
  const train::RunConfig c = train::parse_run_config(doc, CDDS_SOURCE_DIR);
  EXPECT_DOUBLE_EQ(c.td3.tau, 0.01);
  EXPECT_EQ(c.env_type, train::EnvType::kPendulum);
  EXPECT_EQ(c.obs_dim, 3);
}

TEST(RunConfig, WorldMixtureIsRecordedWithAbsolutePaths) {
  const std::string dir = testing::TempDir() + "/mixture_cfg";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/mix.yaml";
  const std::string worlds = std::string(CDDS_SOURCE_DIR) + "/worlds";
  std::ofstream(path) << "env:\n  worlds:\n    - {file: " << worlds << "/maze_10x10.yaml}\n"
                      << "    - {file: ../mixture_world.yaml, weight: 2}\n"
                      << "train: {total_episodes: 3}\n";
  std::ofstream(testing::TempDir() + "/mixture_world.yaml")
      << "name: wall\narena: {width: 5, height: 3}\nstart: {pose: [1, 1.5, 0]}\n";
  const train::RunConfig c = train::load_run_config(path, {});
  ASSERT_EQ(c.wheelchair->worlds.size(), 2u);
  EXPECT_EQ(c.wheelchair->worlds[1].weight, 2.0);
  // The recorded config finds both worlds from anywhere (what --resume and export read).
  const std::string recorded = dir + "/recorded.yaml";
  std::ofstream(recorded) << c.resolved_yaml;
  const train::RunConfig back = train::load_run_config(recorded, {});
  EXPECT_EQ(back.hash, c.hash);
  ASSERT_EQ(back.wheelchair->worlds.size(), 2u);
  EXPECT_EQ(back.wheelchair->worlds[1].spec->name, "wall");
  EXPECT_EQ(back.wheelchair->worlds[1].path[0], '/');
}
