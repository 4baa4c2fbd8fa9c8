#include "cdds/train/run_config.hpp"

#include <filesystem>

#include "cdds/env/pendulum.hpp"

namespace cdds::train {

RunConfig parse_run_config(const io::YamlDoc& doc, const std::string& base_dir) {
  RunConfig c;
  io::MapReader root(doc, doc.root(), "");
  c.seed = root.get<uint64_t>("seed", 1);

  io::MapReader env = root.map("env");
  const std::string type = env.get_choice("type", "wheelchair", {"wheelchair", "pendulum"});
  if (type == "pendulum") {
    c.env_type = EnvType::kPendulum;
    env.finish();
    c.obs_dim = 3;
    c.act_dim = 1;
  } else {
    c.env_type = EnvType::kWheelchair;
    c.wheelchair = std::make_shared<const env::WheelchairEnvConfig>(
        env::parse_wheelchair_env(env, base_dir));
    env::WheelchairEnv probe(c.wheelchair);
    c.obs_dim = probe.obs_dim();
    c.act_dim = probe.act_dim();
  }

  io::MapReader nets = root.map("networks");
  c.networks = rl::parse_networks(nets, c.obs_dim, c.act_dim);
  io::MapReader td3 = root.map("td3");
  c.td3 = rl::parse_td3(td3);
  io::MapReader trainer = root.map("train");
  c.trainer = rl::parse_trainer(trainer);

  io::MapReader ev = root.map("evaluation");
  c.evaluation.every = ev.get_in<int>("every", 20, 0, 1000000);
  c.evaluation.episodes = ev.get_in<int>("episodes", 5, 1, 10000);
  c.evaluation.final_episodes = ev.get_in<int>("final_episodes", 20, 1, 100000);
  ev.finish();

  io::MapReader ck = root.map("checkpoint");
  c.checkpoint.every = ck.get_in<int>("every", 50, 0, 1000000);
  c.checkpoint.replay_buffer = ck.get<bool>("replay_buffer", true);
  c.checkpoint.snapshot_every = ck.get_in<int64_t>("snapshot_every", 0, 0, 1000000000000);
  ck.finish();

  io::MapReader lg = root.map("logging");
  c.logging.progress = lg.get_choice("progress", "auto", {"auto", "bar", "lines", "off"});
  c.logging.log_every = lg.get_in<int>("log_every", 10, 1, 1000000);
  lg.finish();

  if (root.has("deploy")) {
    io::MapReader d = root.map("deploy");
    if (d.has("output_filter")) c.deploy.output_filter = d.get_in<double>("output_filter", 0.0, 0.0, 0.99);
    if (d.has("output_filter_fade_range"))
      c.deploy.output_filter_fade_range = d.get_in<double>("output_filter_fade_range", 0.0, 0.0, 1000.0);
    if (d.has("arbitration")) {
      io::MapReader a = d.map("arbitration");
      c.deploy.arbitration = env::parse_arbitration(a);
    }
    if (d.has("guard")) {
      io::MapReader g = d.map("guard");
      c.deploy.guard = env::parse_guard(g, c.wheelchair ? *c.wheelchair->chair : sim::ChairSpec{});
    }
    d.finish();
  }

  if (c.trainer.total_steps == 0 && c.trainer.total_episodes == 0)
    root.fail("train", "set train.total_steps or train.total_episodes: a run needs an end");
  root.finish();

  c.resolved_yaml = doc.dump();
  c.hash = io::hash_hex(c.resolved_yaml);
  return c;
}

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides) {
  io::YamlDoc doc = io::YamlDoc::load_file(path);
  for (const auto& o : overrides) doc.apply_override(o);
  const std::string base = std::filesystem::path(path).parent_path().string();
  RunConfig c = parse_run_config(doc, base.empty() ? "." : base);
  if (c.wheelchair) {
    // Record the worlds as absolute paths, so that the run directory's config.yaml (read by
    // --resume and export) finds them from anywhere.
    const bool mixture = doc.root()["env"]["worlds"].IsDefined();
    bool changed = false;
    for (size_t i = 0; i < c.wheelchair->worlds.size(); ++i) {
      const std::string& path = c.wheelchair->worlds[i].path;
      const std::string abs = std::filesystem::absolute(path).lexically_normal().string();
      if (abs == path) continue;
      doc.apply_override(mixture ? "env.worlds." + std::to_string(i) + ".file=" + abs
                                 : "env.world=" + abs);
      changed = true;
    }
    if (changed) {
      c.resolved_yaml = doc.dump();
      c.hash = io::hash_hex(c.resolved_yaml);
    }
  }
  return c;
}

std::unique_ptr<env::Env> make_env(const RunConfig& config) {
  if (config.env_type == EnvType::kPendulum) return std::make_unique<env::Pendulum>();
  return std::make_unique<env::WheelchairEnv>(config.wheelchair);
}

}  // namespace cdds::train
