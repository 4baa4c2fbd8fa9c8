// The wheelchair as an RL environment: a Simulation (cdds/sim) plus a simulated user, the
// observation of observation.hpp, the reward of reward.hpp (Eqs. 5-8), termination on collision
// and truncation at max_steps. The config (specs) is shared between environments and immutable.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cdds/deploy/footprint_guard.hpp"
#include "cdds/env/env.hpp"
#include "cdds/env/observation.hpp"
#include "cdds/env/reward.hpp"
#include "cdds/env/simulated_user.hpp"
#include "cdds/sim/faults.hpp"
#include "cdds/sim/simulation.hpp"

namespace cdds::env {

// One training world of a mixture (`env.worlds`).
struct WorldChoice {
  std::string path;                             // the world file, as resolved
  std::vector<std::string> overrides;           // "key=value" strings applied to it; default none
  double weight = 1.0;                          // relative probability per episode; default 1
  std::shared_ptr<const sim::WorldSpec> spec;   // parsed world
};

struct WheelchairEnvConfig {
  // Every world an episode may be drawn from: `env.world` alone, or the `env.worlds` mixture;
  // never empty once parsed.
  std::vector<WorldChoice> worlds;
  std::shared_ptr<const sim::ChairSpec> chair;  // `chair:` (incl. control_period, substeps)
  std::shared_ptr<const sim::LidarSpec> lidar;  // `lidar:`
  int bins = kLidarBins;                       // `observation.bins`: LiDAR sectors; default 21
  // `observation.history`: lags (control steps, strictly increasing, each in [1, 1000]) of the
  // past LiDAR bins appended to the observation (deploy/observation.hpp); default [] = none.
  std::vector<int> history;
  RewardSpec reward;                           // `reward:`
  UserSpec user;                               // `user:`
  int max_steps = 500;                         // steps before truncation; default 500
  // `output_filter`: low-pass coefficient alpha in [0, 1) on the commands of Eq. 4,
  // y_k = alpha y_{k-1} + (1 - alpha) x_k (the first step of an episode passes through); the
  // same filter as cdds_policy's output_filter_alpha, which export sets from it. 0 = off (default).
  double output_filter = 0.0;
  // `output_filter_fade_range` (m): below this nearest LiDAR range the filter fades out linearly,
  // alpha * min(1, r / fade) (deploy/observation.hpp); >= 0; default 0 = alpha everywhere.
  double output_filter_fade_range = 0.0;
  // `action_mode`: "absolute" (paper Eq. 4, default) or "residual" (the action corrects the
  // user's command, a = 0 follows the joystick); cdds/deploy/observation.hpp has both mappings,
  // and export records the mode in meta/action_mapping.
  deploy::ActionMode action_mode = deploy::ActionMode::kAbsolute;
  // `arbitration: {full_range, free_range}` (m): the actor's share of the command falls from 1
  // at a nearest LiDAR range of full_range to 0 at free_range, beyond which the user's command
  // passes through (deploy/observation.hpp, "Authority arbitration"; applied after the output
  // filter, exported as meta/arbitration_*). 0 <= full_range < free_range. Without the section
  // it is off (both 0); with it, full_range defaults to 0.8 m and free_range to 1.5 m (the
  // evaluation's "no obstacle within" distance); free_range 0 turns it off.
  double arbitration_full_range = 0.0;
  double arbitration_free_range = 0.0;
  // `guard: {horizon, margin, memory}` (s, m, m): the footprint guard of
  // deploy/footprint_guard.hpp, applied in training too, last (after the arbitration); export
  // records it as meta/guard_*. Without the section it is off; with it, horizon defaults to
  // 0.1 s, margin to 0.03 m and memory to 2 m.
  deploy::GuardSpec guard;
  // `faults: {lidar, odometry}`: the simulator's sensor faults (sim/faults.hpp; the keys of a
  // fault file's faults.lidar and faults.odometry, docs/formats.md) in training, as domain
  // randomisation: the observation, the output filter, the arbitration and the guard get the
  // measured scan and speeds (the guard each scan's age by its stamp, as cdds eval and the ROS
  // node give it), the reward the true ones. Without the section: none (null), every run as
  // before.
  std::shared_ptr<const sim::FaultSpec> faults;
};

// The chair as the footprint guard models it (footprint, LiDAR mount, motor model).
deploy::ChairModel guard_chair_model(const sim::ChairSpec& chair, const sim::LidarSpec& lidar);
// Reads a `guard: {horizon, margin, memory, backup_after, backup_distance, backup_speed}` map.
// `chair` is the chair the guard's back-up drives: its speed must be within the chair's v_max
// and v_reverse.
deploy::GuardSpec parse_guard(io::MapReader& r, const sim::ChairSpec& chair);

// Reads the `env:` section of a training config:
//   {world, world_overrides | worlds, max_steps, output_filter, output_filter_fade_range,
//    action_mode, arbitration, guard, chair, lidar,
//    observation: {bins, history}, reward, user, faults}
// with `worlds` a list of {file, weight, overrides}: each episode draws one world with
// probability weight / sum of weights (from the reset seed, so runs stay reproducible).
// and calls env.finish(). A relative world path is resolved against the current directory, then
// against `base_dir` (the config file's directory). The world is checked against the chair (start
// footprint) here, so that errors show when the config is read.
WheelchairEnvConfig parse_wheelchair_env(io::MapReader& env, const std::string& base_dir);
// Reads an `arbitration: {full_range, free_range}` map (m; defaults 0.8 and 1.5): returns
// {full_range, free_range}, {0, 0} when free_range is 0 (off); fails on full_range >= free_range.
std::pair<double, double> parse_arbitration(io::MapReader& r);
// A config with every default and the given world file (cdds scan, cdds bench env, tests).
WheelchairEnvConfig default_wheelchair_env(const std::string& world_path,
                                           const std::vector<std::string>& overrides = {});

// Diagnostics of the last step (of the reset, for a fresh episode).
struct StepInfo {
  bool collision = false;          // a contact began during the step (episode terminated)
  double nearest_distance = 0;     // m, footprint to nearest obstacle after the step
  sim::WheelCommands wheel_commands;  // rad/s, references sent to the motors
  sim::Pose pose;                  // after the step
  double v_user = 0;               // m/s, the user's command the agent saw
  double omega_user = 0;           // rad/s
  double v_cmd = 0;                // m/s, the agent's command after Eq. 4
  double omega_cmd = 0;            // rad/s
  double v_chair = 0;              // m/s, measured after the step
  double omega_chair = 0;          // rad/s
  RewardTerms reward;              // the terms of Eqs. 5-8
  int step = 0;                    // steps since reset
  double time = 0;                 // s since reset
};

class WheelchairEnv : public Env {
 public:
  explicit WheelchairEnv(std::shared_ptr<const WheelchairEnvConfig> config);

  int obs_dim() const override {
    return deploy::observation_size(config_->bins, config_->history.size());
  }
  int act_dim() const override { return kActDim; }
  Vec reset(uint64_t seed) override;
  StepResult step(const Vec& action) override;
  // {"dev_v", "dev_omega"}: |v_cmd - v_user| (m/s), |omega_cmd - omega_user| (rad/s) of the step.
  std::vector<std::string> extra_names() const override { return {"dev_v", "dev_omega"}; }

  const StepInfo& info() const { return info_; }
  const sim::Simulation& simulation() const { return *sim_; }
  // Index into config().worlds of the current episode's world.
  size_t world_index() const { return world_index_; }
  const SimulatedUser& user() const { return user_; }
  const WheelchairEnvConfig& config() const { return *config_; }
  // The observation of the current state.
  Vec observation() const;
  // Writes the observation into out[0..obs_dim).
  void observation(float* out) const;
  // The nearest range (m) of the current scan, clipped as the observation's bins.
  double nearest_range() const;

 private:
  std::shared_ptr<const WheelchairEnvConfig> config_;
  std::vector<std::unique_ptr<sim::Simulation>> sims_;  // one per world of the mixture
  sim::Simulation* sim_ = nullptr;                      // the current episode's
  size_t world_index_ = 0;
  SimulatedUser user_;
  StepInfo info_;
  double v_user_ = 0, omega_user_ = 0;  // the user's command for the coming step
  double v_prev_ = 0, omega_prev_ = 0;  // the last filtered actor command, for output_filter
  int steps_ = 0;
  deploy::BinHistory history_;          // the normalised bins of the last steps
  deploy::FootprintGuard guard_;        // off unless config guard.horizon > 0
  std::vector<float> bins_;             // the current scan's normalised bins (obs[0, bins))
  // Bins the current scan into bins_ (once per reset or step) and pushes it to history_.
  void record_bins();
  void observe_guard();  // the guard's observe() of this step
};

}  // namespace cdds::env
