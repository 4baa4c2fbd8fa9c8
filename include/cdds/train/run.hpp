// `cdds train`: one training run from a config to a run directory.
//
//   <out>/config.yaml     the resolved config (overrides applied, world path made absolute)
//   <out>/metrics.csv     one row per training episode
//   <out>/eval.csv        one row per periodic deterministic evaluation
//   <out>/checkpoint.h5   the latest checkpoint (every checkpoint.every episodes, on SIGINT/SIGTERM, at the end)
//   <out>/best_actor.h5   the actor with the best evaluation return so far, among evaluations
//                         after learning started (wheelchair runs)
//   <out>/snapshots/actor_<env steps>.h5   the actor every checkpoint.snapshot_every env steps
//                         (wheelchair runs; none by default)
//   <out>/actor.h5        the final actor (wheelchair runs), the same format as `cdds export`
//   <out>/summary.json    objective (mean return of the last 10 episodes) and final evaluation,
//                         the build's git revision and instruction set
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdds::train {

struct TrainOptions {
  std::string config_path;             // --config
  std::vector<std::string> overrides;  // --set key=value, in order
  std::string out_dir;                 // --out (default runs/<config name>)
  bool has_seed = false;               // --seed given
  uint64_t seed = 0;                   // --seed
  int envs = 0;                        // --envs (0 = the config's train.envs)
  int threads = 0;                     // --threads (0 = the config's train.threads)
  std::string resume_dir;              // --resume
  int64_t stop_after_episodes = 0;     // act as if interrupted once this many episodes are done
                                       // (tests of resume; 0 = off)
  std::string git_revision;            // recorded in exports
  std::string instruction_set;         // the build's -march flag (trained weights depend on it),
                                       // recorded in summary.json; "" = none
};

// Exit codes of a run.
inline constexpr int kExitDone = 0;
inline constexpr int kExitDiverged = 1;
inline constexpr int kExitInterrupted = 130;

// Runs (or resumes) training; returns one of the exit codes above. Bad input throws InputError
// before anything is written.
int run_training(const TrainOptions& options);

}  // namespace cdds::train
