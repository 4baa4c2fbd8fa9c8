// cdds train: a training run from a YAML config (see cdds/train/run.hpp for the run directory).
#include "cdds/core/error.hpp"
#include "cdds/train/run.hpp"
#include "commands.hpp"

namespace cdds::cli {

void register_train(CLI::App& app) {
  auto opt = std::make_shared<train::TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train a TD3 policy from a YAML config");
  cmd->add_option("--config", opt->config_path, "Config file (configs/*.yaml)");
  cmd->add_option("--set", opt->overrides,
                  "Override a config key: key.path=value (repeatable; same validation as the file)");
  cmd->add_option("--out", opt->out_dir, "Run directory (default runs/<config name>)");
  cmd->add_option("--seed", opt->seed, "Base seed (overrides the config's seed)");
  cmd->add_option("--envs", opt->envs,
                  "Environments stepped in parallel (overrides train.envs; recorded in the config)");
  cmd->add_option("--threads", opt->threads,
                  "Cores for environment stepping and updates (default: the config's train.threads)");
  cmd->add_option("--resume", opt->resume_dir, "Continue the run in this directory from its checkpoint");
  cmd->add_option("--stop-after", opt->stop_after_episodes,
                  "Stop as if interrupted once this many episodes are done (checkpoint, exit 130)");
  cmd->callback([opt, cmd] {
    opt->has_seed = cmd->count("--seed") > 0;
    opt->git_revision = git_revision();
    opt->instruction_set = instruction_set();
    g_exit_code = train::run_training(*opt);
  });
}

}  // namespace cdds::cli
