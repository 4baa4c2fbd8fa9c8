#include "cdds/train/export.hpp"

#include "cdds/core/error.hpp"
#include "cdds/nn/mlp_spec.hpp"

namespace cdds::train {

namespace {

void apply(const DeployConfig& o, deploy::PolicyMeta* m) {
  if (o.output_filter) m->output_filter_alpha = *o.output_filter;
  if (o.output_filter_fade_range) m->output_filter_fade_range = *o.output_filter_fade_range;
  if (o.arbitration) {
    m->arbitration_full_range = o.arbitration->first;
    m->arbitration_free_range = o.arbitration->second;
  }
  if (o.guard) m->guard = *o.guard;
  if (o.backup) {
    if ((*o.backup)[0] > 0 && !(m->guard.horizon > 0))
      throw InputError("--backup: the actor has no footprint guard to back up with (give --guard)");
    m->guard.backup_after = (*o.backup)[0];
    m->guard.backup_distance = (*o.backup)[1];
    m->guard.backup_speed = (*o.backup)[2];
  }
  if (o.seen_only) {
    if (o.seen_only->first && !(m->guard.horizon > 0))
      throw InputError("--seen-only: the actor has no footprint guard (give --guard)");
    m->guard.seen_only = o.seen_only->first;
    m->guard.start_free = o.seen_only->second;
  }
  if (o.scan_latency) {
    if (*o.scan_latency > 0 && !(m->guard.horizon > 0))
      throw InputError("--scan-latency: the actor has no footprint guard (give --guard)");
    m->guard.scan_latency = *o.scan_latency;
  }
  if (o.odometry_tolerance) {
    if (*o.odometry_tolerance > 0 && !(m->guard.horizon > 0))
      throw InputError("--odometry-tolerance: the actor has no footprint guard (give --guard)");
    m->guard.odometry_tolerance = *o.odometry_tolerance;
  }
}

}  // namespace

deploy::ActorModel make_actor_model(const nn::Mlp& actor, const RunConfig& config,
                                    const std::string& git_revision) {
  if (config.env_type != EnvType::kWheelchair || !config.wheelchair)
    throw InputError("export: only wheelchair runs can be exported (this run's env.type is not "
                     "wheelchair)");
  const env::WheelchairEnvConfig& wc = *config.wheelchair;
  deploy::ActorModel m;
  for (int i = 0; i < actor.num_layers(); ++i) {
    m.W.emplace_back(actor.weight(i));
    m.b.emplace_back(actor.bias(i));
    switch (actor.activation(i)) {
      case nn::Activation::kRelu: m.activations.emplace_back("relu"); break;
      case nn::Activation::kTanh: m.activations.emplace_back("tanh"); break;
      case nn::Activation::kIdentity: m.activations.emplace_back("linear"); break;
    }
  }
  deploy::PolicyMeta& meta = m.meta;
  meta.lidar_beams = wc.lidar->beams;
  meta.lidar_fov = wc.lidar->fov;
  meta.lidar_range_min = wc.lidar->range_min;
  meta.lidar_range_max = wc.lidar->range_max;
  meta.lidar_bins = wc.bins;
  meta.obs_history = wc.history;
  meta.v_max = wc.chair->v_max;
  meta.omega_max = wc.chair->omega_max;
  meta.control_period = wc.chair->control_period;
  meta.output_filter_alpha = wc.output_filter;
  meta.output_filter_fade_range = wc.output_filter_fade_range;
  meta.arbitration_full_range = wc.arbitration_full_range;
  meta.arbitration_free_range = wc.arbitration_free_range;
  meta.action_mode = wc.action_mode;
  meta.chair = env::guard_chair_model(*wc.chair, *wc.lidar);
  meta.guard = wc.guard;
  apply(config.deploy, &meta);
  meta.config_hash = config.hash;
  meta.git_revision = git_revision;
  deploy::validate_actor(m, "exported actor");
  return m;
}

}  // namespace cdds::train

#include <filesystem>
#include <vector>

#include "cdds/rl/td3.hpp"
#include "cdds/train/checkpoint.hpp"
#include "cdds/train/snapshots.hpp"

namespace cdds::train {

deploy::ActorModel reexported_actor(const std::string& in, const DeployConfig& overrides) {
  deploy::ActorModel model = deploy::load_actor(in);
  apply(overrides, &model.meta);
  return model;
}

void export_actor(const std::string& in, const std::string& out, const DeployConfig& overrides) {
  deploy::save_actor(out, reexported_actor(in, overrides));
}

deploy::ActorModel average_actors(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("average: no actor to average");
  deploy::ActorModel first = deploy::load_actor(paths.front());
  std::vector<Eigen::MatrixXd> W;
  std::vector<Eigen::VectorXd> b;
  for (size_t i = 0; i < first.W.size(); ++i) {
    W.emplace_back(first.W[i].cast<double>());
    b.emplace_back(first.b[i].cast<double>());
  }
  deploy::ActorModel last = first;
  for (size_t k = 1; k < paths.size(); ++k) {
    last = deploy::load_actor(paths[k]);
    if (deploy::layer_sizes(last) != deploy::layer_sizes(first) ||
        last.activations != first.activations)
      throw InputError(paths[k] + ": its layers differ from those of " + paths.front() +
                       " (actors of one run only can be averaged)");
    for (size_t i = 0; i < W.size(); ++i) {
      W[i] += last.W[i].cast<double>();
      b[i] += last.b[i].cast<double>();
    }
  }
  const double n = static_cast<double>(paths.size());
  for (size_t i = 0; i < W.size(); ++i) {
    last.W[i] = (W[i] / n).cast<float>();
    last.b[i] = (b[i] / n).cast<float>();
  }
  return last;
}

deploy::ActorModel run_actor(const std::string& run_dir, const std::string& which,
                             const std::string& git_revision, const DeployConfig& overrides,
                             int average_last) {
  namespace fs = std::filesystem;
  const fs::path dir(run_dir);
  if (!fs::exists(dir / "config.yaml"))
    throw InputError("--run " + run_dir + ": not a run directory (no config.yaml)");
  if (which == "average") {
    if (average_last < 1)
      throw InputError("--last: expected a positive number of snapshots, got " +
                       std::to_string(average_last));
    std::vector<std::string> snaps;
    for (const auto& snapshot : list_snapshots(dir / "snapshots"))
      snaps.push_back(snapshot.second.string());
    if (static_cast<int>(snaps.size()) < average_last)
      throw InputError("--run " + run_dir + ": --last " + std::to_string(average_last) +
                       " snapshots asked, snapshots/ holds " + std::to_string(snaps.size()) +
                       " (checkpoint.snapshot_every writes them)");
    snaps.erase(snaps.begin(), snaps.end() - average_last);
    deploy::ActorModel model = average_actors(snaps);
    apply(overrides, &model.meta);
    model.content_sha256.clear();  // made here: no file holds it yet
    return model;
  }
  if (which == "best" || which == "selected") {
    const fs::path file = dir / (which == "best" ? "best_actor.h5" : "selected_actor.h5");
    if (!fs::exists(file))
      throw InputError("--run " + run_dir + ": no " + file.filename().string() +
                       (which == "best" ? " yet (it is written at the first evaluation); use "
                                          "--which latest"
                                        : " (tools/select_actor.sh writes it)"));
    return reexported_actor(file.string(), overrides);
  }
  if (which != "latest")
    throw InputError("--which: must be best, latest, selected or average, got \"" + which + "\"");
  const RunConfig cfg = load_run_config((dir / "config.yaml").string(), {});
  const fs::path ckpt = dir / "checkpoint.h5";
  if (!fs::exists(ckpt)) throw InputError("--run " + run_dir + ": no checkpoint.h5");
  const CheckpointHeader header = read_checkpoint_header(ckpt.string());
  if (header.config_hash != cfg.hash)
    throw InputError(ckpt.string() + ": written for config " + header.config_hash +
                     ", but config.yaml hashes to " + cfg.hash);
  rl::Td3 td3(cfg.td3, cfg.networks, cfg.obs_dim, cfg.act_dim, 0);
  load_checkpoint(ckpt.string(), [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { td3.visit(v); });
  });
  deploy::ActorModel model = make_actor_model(td3.actor(), cfg, git_revision);
  model.meta.config_hash = header.config_hash;
  apply(overrides, &model.meta);
  return model;
}

void export_run(const std::string& run_dir, const std::string& out, const std::string& which,
                const std::string& git_revision, const DeployConfig& overrides, int average_last) {
  deploy::save_actor(out, run_actor(run_dir, which, git_revision, overrides, average_last));
}
}  // namespace cdds::train
