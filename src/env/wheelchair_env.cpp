#include "cdds/env/wheelchair_env.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"

namespace cdds::env {

namespace {

bool file_exists(const std::string& p) { return static_cast<bool>(std::ifstream(p)); }

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || path[0] == '/' || file_exists(path) || base_dir.empty()) return path;
  const std::string alt = base_dir + "/" + path;
  return file_exists(alt) ? alt : path;
}

}  // namespace

deploy::GuardSpec parse_guard(io::MapReader& r, const sim::ChairSpec& chair) {
  deploy::GuardSpec g;
  g.horizon = r.get_in<double>("horizon", deploy::kGuardHorizon, 0.0, 10.0);
  g.margin = r.get_in<double>("margin", g.margin, 0.0, 1.0);
  g.memory = r.get_in<double>("memory", g.memory, 0.0, 20.0);
  g.backup_after = r.get_in<double>("backup_after", g.backup_after, 0.0, 10.0);
  g.backup_distance = r.get_in<double>("backup_distance", g.backup_distance, 0.0, 2.0);
  g.backup_speed = r.get_in<double>("backup_speed", g.backup_speed, 1e-3, 10.0);
  g.seen_only = r.get<bool>("seen_only", g.seen_only);
  g.start_free = r.get_in<double>("start_free", g.start_free, 0.0, 2.0);
  g.scan_latency = r.get_in<int>("scan_latency", g.scan_latency, 0, deploy::kMaxScanLatency);
  g.odometry_tolerance = r.get_in<double>("odometry_tolerance", g.odometry_tolerance, 0.0, 0.5);
  const double reverse = std::min(chair.v_max, chair.v_reverse);
  if (g.backup_after > 0 && g.backup_speed > reverse) {
    std::ostringstream msg;
    msg << "must be at most the chair's reverse limit, min(chair.v_max, chair.v_reverse) = "
        << reverse << " m/s, got " << g.backup_speed;
    r.fail("backup_speed", msg.str());
  }
  r.finish();
  return g;
}

deploy::ChairModel guard_chair_model(const sim::ChairSpec& chair, const sim::LidarSpec& lidar) {
  deploy::ChairModel m;
  m.length = chair.length;
  m.width = chair.width;
  m.lidar_x = lidar.mount_x;
  m.lidar_y = lidar.mount_y;
  m.wheel_radius = chair.wheel_radius;
  m.half_track = chair.d;
  m.motor_tau = chair.motor_tau;
  m.wheel_accel_max = chair.accel_max;
  m.wheel_speed_max = chair.wheel_speed_max;
  m.motor_steps = chair.substeps;
  return m;
}

std::pair<double, double> parse_arbitration(io::MapReader& r) {
  const double free_range = r.get_in<double>("free_range", 1.5, 0.0, 1000.0);
  const double full_range = r.get_in<double>("full_range", 0.8, 0.0, 1000.0);
  r.finish();
  if (free_range == 0) return {0.0, 0.0};  // off
  if (!(full_range < free_range)) r.fail("full_range", "must be below free_range");
  return {full_range, free_range};
}

WheelchairEnvConfig parse_wheelchair_env(io::MapReader& env, const std::string& base_dir) {
  WheelchairEnvConfig c;
  const auto find_world = [&](io::MapReader& r, const std::string& key) {
    const std::string given = r.require<std::string>(key);
    const std::string path = resolve(given, base_dir);
    if (!file_exists(path))
      r.fail(key, "cannot open world file \"" + given + "\" (looked in . and " +
                      (base_dir.empty() ? "." : base_dir) + ")");
    return path;
  };
  if (env.has("worlds")) {
    if (env.has("world") || env.has("world_overrides"))
      env.fail("worlds", "give either world (and world_overrides) or worlds, not both");
    const YAML::Node list = env.sequence("worlds");
    if (list.size() == 0) env.fail("worlds", "must list at least one world");
    for (size_t i = 0; i < list.size(); ++i) {
      io::MapReader w = env.element("worlds", list, i);
      WorldChoice choice;
      choice.path = find_world(w, "file");
      choice.weight = w.get_in<double>("weight", choice.weight, 0.0, 1e9);
      choice.overrides = w.get<std::vector<std::string>>("overrides", {});
      w.finish();
      c.worlds.push_back(std::move(choice));
    }
    double total = 0;
    for (const WorldChoice& w : c.worlds) total += w.weight;
    if (!(total > 0)) env.fail("worlds", "the weights must not all be 0");
  } else {
    WorldChoice choice;
    choice.path = find_world(env, "world");
    choice.overrides = env.get<std::vector<std::string>>("world_overrides", {});
    c.worlds.push_back(std::move(choice));
  }
  c.max_steps = env.get_in<int>("max_steps", c.max_steps, 1, 100000000);
  c.output_filter = env.get_in<double>("output_filter", c.output_filter, 0.0, 0.99);
  c.output_filter_fade_range =
      env.get_in<double>("output_filter_fade_range", c.output_filter_fade_range, 0.0, 1000.0);
  const std::string mode = env.get_choice("action_mode", "absolute", {"absolute", "residual"});
  c.action_mode =
      mode == "residual" ? deploy::ActionMode::kResidual : deploy::ActionMode::kAbsolute;
  if (env.has("arbitration")) {
    io::MapReader r = env.map("arbitration");
    std::tie(c.arbitration_full_range, c.arbitration_free_range) = parse_arbitration(r);
  }
  {
    io::MapReader r = env.map("chair");
    c.chair = std::make_shared<const sim::ChairSpec>(sim::parse_chair(r));
  }
  if (env.has("guard")) {
    io::MapReader r = env.map("guard");
    c.guard = parse_guard(r, *c.chair);
  }
  {
    io::MapReader r = env.map("lidar");
    c.lidar = std::make_shared<const sim::LidarSpec>(sim::parse_lidar(r));
  }
  {
    io::MapReader r = env.map("observation");
    c.bins = r.get_in<int>("bins", c.bins, 1, 100000);
    if (c.bins > c.lidar->beams) r.fail("bins", "must not exceed lidar.beams");
    c.history = r.get<std::vector<int>>("history", {});
    const std::string why = deploy::history_error(c.history);
    if (!why.empty()) r.fail("history", why);
    r.finish();
  }
  {
    io::MapReader r = env.map("reward");
    c.reward = parse_reward(r);
  }
  {
    io::MapReader r = env.map("user");
    c.user = parse_user(r);
  }
  if (env.has("faults")) {
    io::MapReader r = env.map("faults");
    c.faults = std::make_shared<const sim::FaultSpec>(sim::parse_faults(r));
    r.finish();
  }
  env.finish();
  for (WorldChoice& w : c.worlds) {
    w.spec = std::make_shared<const sim::WorldSpec>(sim::load_world(w.path, w.overrides));
    sim::Simulation check(w.spec, c.chair, c.lidar);  // throws if the start footprint is blocked
  }
  return c;
}

WheelchairEnvConfig default_wheelchair_env(const std::string& world_path,
                                           const std::vector<std::string>& overrides) {
  io::YamlDoc doc = io::YamlDoc::from_string("{}", "(defaults)");
  io::MapReader r(doc, doc.root(), "env");
  WheelchairEnvConfig c;
  {
    io::MapReader m = r.map("chair");
    c.chair = std::make_shared<const sim::ChairSpec>(sim::parse_chair(m));
  }
  {
    io::MapReader m = r.map("lidar");
    c.lidar = std::make_shared<const sim::LidarSpec>(sim::parse_lidar(m));
  }
  c.worlds.push_back(WorldChoice{world_path, overrides, 1.0,
                                 std::make_shared<const sim::WorldSpec>(
                                     sim::load_world(world_path, overrides))});
  return c;
}

WheelchairEnv::WheelchairEnv(std::shared_ptr<const WheelchairEnvConfig> config)
    : config_(std::move(config)) {
  if (config_->worlds.empty()) throw InputError("WheelchairEnv: the config lists no world");
  for (const WorldChoice& w : config_->worlds) {
    sims_.push_back(std::make_unique<sim::Simulation>(w.spec, config_->chair, config_->lidar,
                                                      config_->faults));
  }
  sim_ = sims_[0].get();
  history_ = deploy::BinHistory(config_->bins, config_->history);
  bins_.assign(static_cast<size_t>(config_->bins), 0.0f);
  const sim::LidarSpec& lidar = *config_->lidar;
  guard_ = deploy::FootprintGuard(
      config_->guard, guard_chair_model(*config_->chair, lidar),
      {lidar.beams, lidar.fov, lidar.range_max, lidar.range_min, config_->chair->control_period,
       config_->chair->v_max, config_->chair->omega_max});
  record_bins();  // observation() before the first reset sees the idle scan, as before
}

void WheelchairEnv::observation(float* out) const {
  const auto& c = *config_->chair;
  std::copy(bins_.begin(), bins_.end(), out);
  speed_features(v_user_, omega_user_, sim_->measured_v(), sim_->measured_omega(), c.v_max,
                 c.omega_max, out + config_->bins);
  history_.write(out + config_->bins + kObsExtras);
}

void WheelchairEnv::record_bins() {
  const auto& l = *config_->lidar;
  lidar_bins(sim_->measured_scan().data(), l.beams, config_->bins, static_cast<float>(l.range_min),
             static_cast<float>(l.range_max), bins_.data());
  history_.push(bins_.data());
}

void WheelchairEnv::observe_guard() {
  // What the deployed guard gets: the measured scan, with its age by its stamp, and speeds.
  if (config_->faults) guard_.set_scan_age(sim_->measured_scan_stamp_age());
  guard_.observe(sim_->measured_scan().data(), sim_->measured_v(), sim_->measured_omega());
}

Vec WheelchairEnv::observation() const {
  Vec obs(obs_dim());
  observation(obs.data());
  return obs;
}

double WheelchairEnv::nearest_range() const {
  const sim::LidarSpec& l = *config_->lidar;
  const std::vector<float>& scan = sim_->measured_scan();
  return deploy::nearest_range(scan.data(), static_cast<int>(scan.size()),
                               static_cast<float>(l.range_min), static_cast<float>(l.range_max));
}

Vec WheelchairEnv::reset(uint64_t seed) {
  const std::vector<WorldChoice>& worlds = config_->worlds;
  world_index_ = 0;
  if (worlds.size() > 1) {  // draw this episode's world (a seed stream of its own)
    double total = 0;
    for (const WorldChoice& w : worlds) total += w.weight;
    Rng rng(derive_seed(seed, 2));
    double u = rng.uniform() * total;
    while (world_index_ + 1 < worlds.size() && u >= worlds[world_index_].weight) {
      u -= worlds[world_index_].weight;
      ++world_index_;
    }
  }
  sim_ = sims_[world_index_].get();
  sim_->reset(derive_seed(seed, 0));
  const sim::ChairSpec& c = *config_->chair;
  user_.reset(config_->user, *worlds[world_index_].spec, sim_->pose(), derive_seed(seed, 1),
              c.control_period, c.v_max, c.omega_max);
  steps_ = 0;
  history_.clear();
  record_bins();
  guard_.clear();
  observe_guard();
  user_.command(sim_->pose(), &v_user_, &omega_user_);
  info_ = StepInfo{};
  info_.collision = sim_->collided();
  info_.nearest_distance = sim_->nearest_obstacle_distance();
  info_.pose = sim_->pose();
  info_.v_user = v_user_;
  info_.omega_user = omega_user_;
  return observation();
}

StepResult WheelchairEnv::step(const Vec& action) {
  const sim::ChairSpec& c = *config_->chair;
  double v_cmd = 0, omega_cmd = 0;
  const float a1 = static_cast<float>(action.size() > 0 ? action[0] : -1.0);
  const float a2 = static_cast<float>(action.size() > 1 ? action[1] : 0.0);
  deploy::map_action(config_->action_mode, a1, a2, v_user_, omega_user_, c.v_max, c.omega_max,
                     &v_cmd, &omega_cmd);
  const bool needs_range =
      config_->output_filter_fade_range > 0 || config_->arbitration_free_range > 0;
  const double range = needs_range ? nearest_range() : 0.0;
  const double alpha =
      deploy::filter_coefficient(config_->output_filter, range, config_->output_filter_fade_range);
  if (alpha > 0 && steps_ > 0) {  // as deploy::Policy: the first command passes through
    v_cmd = alpha * v_prev_ + (1 - alpha) * v_cmd;
    omega_cmd = alpha * omega_prev_ + (1 - alpha) * omega_cmd;
  }
  v_prev_ = v_cmd;
  omega_prev_ = omega_cmd;
  if (config_->arbitration_free_range > 0) {
    const double w = deploy::actor_authority(range, config_->arbitration_full_range,
                                             config_->arbitration_free_range);
    v_cmd = w * v_cmd + (1 - w) * v_user_;
    omega_cmd = w * omega_cmd + (1 - w) * omega_user_;
  }
  const double v_unguarded = v_cmd, omega_unguarded = omega_cmd;
  guard_.apply(&v_cmd, &omega_cmd, v_user_, omega_user_);  // as deploy::Policy::act_scan, last
  const double guard_change = std::abs(v_cmd - v_unguarded) / c.v_max +
                              std::abs(omega_cmd - omega_unguarded) / c.omega_max;
  const sim::WheelCommands previous_wheels = info_.wheel_commands;
  sim_->step(v_cmd, omega_cmd);
  ++steps_;
  record_bins();
  observe_guard();
  StepInfo& in = info_;
  in.collision = sim_->collided();
  in.nearest_distance = sim_->nearest_obstacle_distance();
  in.wheel_commands = sim_->wheel_commands();
  in.pose = sim_->pose();
  in.v_user = v_user_;
  in.omega_user = omega_user_;
  in.v_cmd = v_cmd;
  in.omega_cmd = omega_cmd;
  in.v_chair = sim_->v();
  in.omega_chair = sim_->omega();
  // Eq. 9's rate of change of the wheel commands, from the second step on (as eval counts it).
  const double jerk = steps_ > 1 ? (std::abs(in.wheel_commands.left - previous_wheels.left) +
                                    std::abs(in.wheel_commands.right - previous_wheels.right)) /
                                       (2.0 * c.control_period)
                                 : 0.0;
  const RewardSpec& rs = config_->reward;
  const double asymmetry =
      rs.k_center > 0 ? lateral_asymmetry(sim_->scan().data(), config_->lidar->beams,
                                          config_->lidar->fov, rs.center_range)
                      : 0.0;
  in.reward = compute_reward(rs, in.collision, in.nearest_distance, v_user_, v_cmd, omega_user_,
                             omega_cmd, jerk, guard_change, asymmetry);
  in.step = steps_;
  in.time = sim_->time();

  StepResult r;
  r.reward = static_cast<float>(in.reward.total);
  r.terminated = in.collision;
  r.truncated = !r.terminated && steps_ >= config_->max_steps;
  r.extras[0] = static_cast<float>(std::abs(v_cmd - v_user_));
  r.extras[1] = static_cast<float>(std::abs(omega_cmd - omega_user_));
  user_.command(sim_->pose(), &v_user_, &omega_user_);
  r.obs = observation();
  return r;
}

}  // namespace cdds::env
