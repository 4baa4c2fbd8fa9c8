// The whole configuration of a training run, read strictly from one YAML file plus --set
// overrides. Each component parses its own section:
//
//   seed: 1                 # base seed of the run (networks, episodes, noise, replay sampling)
//   env: {type: wheelchair, ...}   # cdds/env/wheelchair_env.hpp (type pendulum: Pendulum-v1)
//   networks: {...}         # cdds/rl/networks_config.hpp
//   td3: {...}              # cdds/rl/td3_config.hpp
//   train: {...}            # cdds/rl/trainer_config.hpp
//   evaluation: {...}       # EvaluationConfig below
//   checkpoint: {...}       # CheckpointConfig below
//   logging: {...}          # LoggingConfig below
//   deploy: {...}           # DeployConfig below
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cdds/deploy/footprint_guard.hpp"
#include "cdds/env/env.hpp"
#include "cdds/env/wheelchair_env.hpp"
#include "cdds/io/yaml_reader.hpp"
#include "cdds/rl/networks_config.hpp"
#include "cdds/rl/td3_config.hpp"
#include "cdds/rl/trainer_config.hpp"

namespace cdds::train {

struct EvaluationConfig {
  int every = 20;           // episodes between deterministic evaluations (0 = only at the end); 20
  int episodes = 5;         // episodes per periodic evaluation; default 5
  int final_episodes = 20;  // episodes of the final evaluation (summary.json); default 20
};

struct CheckpointConfig {
  int every = 50;             // episodes between checkpoints (0 = only at the end); default 50
  bool replay_buffer = true;  // store the replay buffer (needed for a bit-identical resume); true
  // env steps between actor snapshots (<out>/snapshots/, for choosing an actor afterwards, e.g.
  // with tools/select_actor.sh); one is written at the first episode end past each multiple;
  // 0 = none; default 0
  int64_t snapshot_every = 0;
};

struct LoggingConfig {
  std::string progress = "auto";  // auto (bar on a terminal), bar, lines, off; default auto
  int log_every = 10;             // episodes between log lines when not a bar; default 10
};

// `deploy:` what the exported actor (actor.h5, best_actor.h5, cdds export) does with its
// commands, when it differs from training: the output filter and the authority arbitration of
// cdds/deploy/observation.hpp, and the footprint guard of cdds/deploy/footprint_guard.hpp.
// Training ignores this section. Each item defaults to the env's.
struct DeployConfig {
  std::optional<double> output_filter;             // alpha in [0, 1); default env.output_filter
  std::optional<double> output_filter_fade_range;  // m, >= 0; default env.output_filter_fade_range
  // {full_range, free_range} (m), {0, 0} = off; default env.arbitration
  std::optional<std::pair<double, double>> arbitration;
  // `guard: {horizon, margin, memory, backup_after, backup_distance, backup_speed, seen_only,
  // start_free}` (s, m, m, s, m, m/s, bool, m; deploy/footprint_guard.hpp); default env.guard
  std::optional<deploy::GuardSpec> guard;
  // {backup_after, backup_distance, backup_speed} (s, m, m/s) set on the guard after `guard`
  // (cdds export --backup); default the guard's own
  std::optional<std::array<double, 3>> backup;
  // {seen_only, start_free} (bool, m) set on the guard after `guard` (cdds export --seen-only);
  // default the guard's own
  std::optional<std::pair<bool, double>> seen_only;
  // control periods (cdds export --scan-latency): the guard's scan_latency; default its own
  std::optional<int> scan_latency;
  // (cdds export --odometry-tolerance): the guard's odometry_tolerance; default its own
  std::optional<double> odometry_tolerance;
};

enum class EnvType { kWheelchair, kPendulum };

struct RunConfig {
  uint64_t seed = 1;                // base seed; default 1
  EnvType env_type = EnvType::kWheelchair;  // env.type: wheelchair (default) or pendulum
  std::shared_ptr<const env::WheelchairEnvConfig> wheelchair;  // set for the wheelchair
  int obs_dim = 0, act_dim = 0;     // of the environment
  rl::NetworksConfig networks;
  rl::Td3Config td3;
  rl::TrainerConfig trainer;
  EvaluationConfig evaluation;
  CheckpointConfig checkpoint;
  LoggingConfig logging;
  DeployConfig deploy;
  std::string resolved_yaml;        // the document with overrides, as recorded in the run
  std::string hash;                 // hash of resolved_yaml
};

// Parses and validates everything; an InputError names file:line: key (or --set key).
// `base_dir` resolves relative world paths (the config file's directory).
RunConfig parse_run_config(const io::YamlDoc& doc, const std::string& base_dir);

// Loads `path`, applies the overrides ("key=value") and parses it.
RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides);

// One environment of the run's type.
std::unique_ptr<env::Env> make_env(const RunConfig& config);

}  // namespace cdds::train
