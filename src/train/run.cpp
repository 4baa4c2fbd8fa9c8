#include "cdds/train/run.hpp"

#include "cdds/train/curves.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"
#include "cdds/deploy/actor_model.hpp"
#include "cdds/io/text_writers.hpp"
#include "cdds/rl/replay_buffer.hpp"
#include "cdds/rl/td3.hpp"
#include "cdds/rl/trainer.hpp"
#include "cdds/train/checkpoint.hpp"
#include "cdds/train/export.hpp"
#include "cdds/train/interrupt.hpp"
#include "cdds/train/progress.hpp"
#include "cdds/train/run_config.hpp"
#include "cdds/train/snapshots.hpp"

namespace cdds::train {

namespace fs = std::filesystem;

namespace {

constexpr int kRecent = 10;  // episodes in the objective (the paper's "last 10 episodes")

// The run's own state, saved in checkpoints under "run/" next to the components'.
struct RunState {
  double wall_time = 0;  // s of training over every session of the run
  double best_eval = -std::numeric_limits<double>::infinity();  // best evaluation return
  Eigen::VectorXf best_params;       // actor parameters of the best evaluation
  std::deque<double> recent_return;  // returns of the last kRecent episodes
  std::deque<double> recent_collision;  // 1 if that episode terminated

  void visit(StateVisitor& v) {
    v.doubles("run/wall_time", &wall_time, 1);
    v.doubles("run/best_eval", &best_eval, 1);
    v.floats("run/best_params", best_params.data(), static_cast<size_t>(best_params.size()));
    int64_t n = static_cast<int64_t>(recent_return.size());
    v.int64s("run/recent_count", &n, 1);
    std::vector<double> buf(2 * kRecent, 0.0);
    for (int64_t i = 0; i < n && !v.reading(); ++i) {
      buf[i] = recent_return[i];
      buf[kRecent + i] = recent_collision[i];
    }
    v.doubles("run/recent", buf.data(), buf.size());
    if (v.reading()) {
      if (n < 0 || n > kRecent) throw InputError("checkpoint: run/recent_count out of range");
      recent_return.assign(buf.begin(), buf.begin() + n);
      recent_collision.assign(buf.begin() + kRecent, buf.begin() + kRecent + n);
    }
  }
  void push(double ret, bool collided) {
    recent_return.push_back(ret);
    recent_collision.push_back(collided ? 1 : 0);
    if (recent_return.size() > kRecent) {
      recent_return.pop_front();
      recent_collision.pop_front();
    }
  }
  double mean_recent_return() const {
    if (recent_return.empty()) return std::nan("");
    double s = 0;
    for (double r : recent_return) s += r;
    return s / recent_return.size();
  }
  double recent_collision_rate() const {
    if (recent_collision.empty()) return 0;
    double s = 0;
    for (double c : recent_collision) s += c;
    return s / recent_collision.size();
  }
};

// Keeps the header and the rows whose first column (an episode count) is <= `episodes`: after a
// resume, rows written after the checkpoint (by a run killed without a clean stop) go away.
void truncate_csv(const fs::path& path, int64_t episodes) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, kept;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      kept += line + "\n";
      header = false;
      continue;
    }
    const auto comma = line.find(',');
    long long ep = 0;
    try {
      ep = std::stoll(line.substr(0, comma));
    } catch (const std::exception&) {
      continue;
    }
    if (ep <= episodes) kept += line + "\n";
  }
  in.close();
  io::write_text_atomic(path.string(), kept);
}

// After a resume, snapshots written past the checkpoint (by a run killed without a clean stop)
// go away, as the CSV rows do: the resumed run writes its own.
void remove_snapshots_after(const fs::path& snapshots, int64_t env_steps) {
  std::error_code ec;
  for (const auto& [steps, path] : list_snapshots(snapshots))
    if (steps > env_steps) fs::remove(path, ec);
}

struct Evaluation {
  double return_mean = 0, return_std = 0, collision_rate = 0, length_mean = 0;
  std::vector<double> extras_mean;
  int episodes = 0;
};

Evaluation summarise(const rl::EvalResult& r) {
  Evaluation e;
  e.episodes = static_cast<int>(r.returns.size());
  if (e.episodes == 0) return e;
  double s2 = 0;
  for (size_t i = 0; i < r.returns.size(); ++i) {
    e.length_mean += r.lengths[i];
    s2 += r.returns[i] * r.returns[i];
  }
  e.return_mean = r.mean_return;
  e.length_mean /= e.episodes;
  e.return_std = std::sqrt(std::max(0.0, s2 / e.episodes - e.return_mean * e.return_mean));
  e.collision_rate = static_cast<double>(r.terminated) / e.episodes;
  e.extras_mean = r.extras_mean;
  return e;
}

double extra(const Evaluation& e, size_t i) {
  return i < e.extras_mean.size() ? e.extras_mean[i] : std::nan("");
}

bool all_finite(const rl::Td3& td3) {
  return td3.actor().params().allFinite() && td3.critic1().params().allFinite() &&
         td3.critic2().params().allFinite();
}

std::string default_out_dir(const std::string& config_path) {
  return (fs::path("runs") / fs::path(config_path).stem()).string();
}

bool dir_has_files(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir, ec) && fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
}

// The run's learning curves (curves.html, curves.svg); a failure to draw them is a warning, not
// a failed run.
void write_curves(const fs::path& dir) {
  try {
    write_learning_curves({dir.string()}, dir.string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds: warning: learning curves not written: %s\n", e.what());
  }
}

// The run directory and its config, validated before anything is written: a new run's
// (--config, --set, --seed, --envs; --out must be empty) or a resumed one's (config.yaml and
// checkpoint.h5 of --resume, which must agree).
struct RunDir {
  fs::path dir;
  RunConfig cfg;
  bool resuming = false;
};

RunDir open_run_dir(const TrainOptions& opt) {
  RunDir r;
  r.resuming = !opt.resume_dir.empty();
  if (r.resuming) {
    r.dir = opt.resume_dir;
    if (!fs::exists(r.dir / "config.yaml"))
      throw InputError("--resume " + opt.resume_dir + ": not a run directory (no config.yaml)");
    if (!fs::exists(r.dir / "checkpoint.h5"))
      throw InputError("--resume " + opt.resume_dir + ": no checkpoint.h5 to resume from");
    if (!opt.config_path.empty() || !opt.overrides.empty() || opt.has_seed || opt.envs > 0)
      throw InputError("--resume continues a run with its recorded config: drop --config, --set, "
                       "--seed and --envs");
    r.cfg = load_run_config((r.dir / "config.yaml").string(), {});
    const CheckpointHeader header = read_checkpoint_header((r.dir / "checkpoint.h5").string());
    if (header.config_hash != r.cfg.hash)
      throw InputError((r.dir / "checkpoint.h5").string() + ": written for config " +
                       header.config_hash + ", but config.yaml hashes to " + r.cfg.hash +
                       " (was config.yaml edited?)");
  } else {
    if (opt.config_path.empty()) throw InputError("train: give --config FILE or --resume DIR");
    std::vector<std::string> overrides = opt.overrides;
    if (opt.has_seed) overrides.push_back("seed=" + std::to_string(opt.seed));
    if (opt.envs > 0) overrides.push_back("train.envs=" + std::to_string(opt.envs));
    r.cfg = load_run_config(opt.config_path, overrides);
    r.dir = opt.out_dir.empty() ? default_out_dir(opt.config_path) : opt.out_dir;
    if (dir_has_files(r.dir))
      throw InputError("--out " + r.dir.string() +
                       ": already holds files; continue that run with --resume " + r.dir.string() +
                       " or choose another --out");
  }
  if (opt.threads > 0) r.cfg.trainer.threads = opt.threads;
  std::error_code ec;
  fs::create_directories(r.dir, ec);
  if (ec) throw RuntimeError(r.dir.string() + ": cannot create directory: " + ec.message());
  if (!r.resuming) io::write_text_atomic((r.dir / "config.yaml").string(), r.cfg.resolved_yaml);
  return r;
}

std::vector<std::unique_ptr<env::Env>> make_envs(const RunConfig& cfg) {
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < cfg.trainer.envs; ++i) envs.push_back(make_env(cfg));
  return envs;
}

// One training run: its components (each drawing from its own stream of the run's seed), its
// outputs (metrics.csv, eval.csv, snapshots/, checkpoint.h5, summary.json, the actors) and the
// loop, one round (an episode in each environment) at a time, as named phases.
class TrainingRun {
 public:
  TrainingRun(const TrainOptions& opt, RunDir run)
      : opt_(opt),
        dir_(std::move(run.dir)),
        cfg_(std::move(run.cfg)),
        resuming_(run.resuming),
        td3_(cfg_.td3, cfg_.networks, cfg_.obs_dim, cfg_.act_dim, derive_seed(cfg_.seed, 1)),
        buffer_(cfg_.obs_dim, cfg_.act_dim, cfg_.trainer.buffer_capacity,
                derive_seed(cfg_.seed, 2)),
        trainer_(cfg_.trainer, make_envs(cfg_), td3_, buffer_, derive_seed(cfg_.seed, 3)),
        eval_env_(make_env(cfg_)),
        eval_seed_(derive_seed(cfg_.seed, 4)),
        extra_names_(eval_env_->extra_names()),
        ckpt_(dir_ / "checkpoint.h5"),
        wheelchair_(cfg_.env_type == EnvType::kWheelchair),
        snap_every_(wheelchair_ ? cfg_.checkpoint.snapshot_every : 0),
        progress_(cfg_.logging.progress, cfg_.logging.log_every) {
    rs_.best_params = td3_.actor().params();
    if (resuming_) {
      load_checkpoint(ckpt_.string(), visitor());
      truncate_csv(dir_ / "metrics.csv", trainer_.episodes());
      truncate_csv(dir_ / "eval.csv", trainer_.episodes());
      remove_snapshots_after(dir_ / "snapshots", trainer_.env_steps());
    }
    open_outputs();
  }

  int run() {
    InterruptGuard interrupt;
    auto last = std::chrono::steady_clock::now();
    while (!trainer_.finished()) {
      const int64_t episodes_before = trainer_.episodes();
      const int64_t steps_before = trainer_.env_steps();
      const std::vector<rl::EpisodeStats> round = trainer_.run_round();  // collect and update
      const auto now = std::chrono::steady_clock::now();
      const double round_s = std::chrono::duration<double>(now - last).count();
      last = now;
      rs_.wall_time += round_s;
      record(round);
      if (diverged(round)) return stop_diverged();
      const int64_t done = trainer_.episodes();
      if (crossed(cfg_.evaluation.every, episodes_before, done)) evaluate();
      // The snapshot before the checkpoint: a run killed between the two writes it again on resume.
      if (crossed(snap_every_, steps_before, trainer_.env_steps())) snapshot();
      if (crossed(cfg_.checkpoint.every, episodes_before, done)) checkpoint();
      report(round, steps_before, round_s);
      if (InterruptGuard::requested() ||
          (opt_.stop_after_episodes > 0 && done >= opt_.stop_after_episodes &&
           !trainer_.finished()))
        return stop_interrupted();
    }
    return finish();
  }

 private:
  static bool crossed(int64_t every, int64_t before, int64_t after) {
    return every > 0 && before / every != after / every;
  }

  // Every component's state, in the checkpoint's order.
  VisitAll visitor() {
    return [this](const std::function<void(const std::string&, const ComponentVisit&)>& fn) {
      fn("", [this](StateVisitor& v) { td3_.visit(v); });
      if (cfg_.checkpoint.replay_buffer) fn("", [this](StateVisitor& v) { buffer_.visit(v); });
      fn("", [this](StateVisitor& v) { trainer_.visit(v); });
      fn("", [this](StateVisitor& v) { rs_.visit(v); });
    };
  }

  void open_outputs() {
    std::vector<std::string> metrics_header = {"episode", "env_steps", "return", "length",
                                               "collision"};
    for (const auto& n : extra_names_) metrics_header.push_back(n);
    for (const char* n : {"critic_loss", "actor_loss", "mean_q", "sigma", "updates_per_s",
                          "wall_time"})
      metrics_header.emplace_back(n);
    metrics_ = std::make_unique<io::CsvWriter>((dir_ / "metrics.csv").string(), metrics_header,
                                               resuming_);
    std::vector<std::string> eval_header = {"episode", "env_steps", "return_mean", "return_std",
                                            "collision_rate", "length_mean"};
    for (const auto& n : extra_names_) eval_header.push_back(n);
    eval_header.emplace_back("best");
    eval_csv_ = std::make_unique<io::CsvWriter>((dir_ / "eval.csv").string(), eval_header,
                                                resuming_);
    progress_.note(std::string(resuming_ ? "resuming " : "training ") + dir_.string() +
                   " (config " + cfg_.hash + ", " + std::to_string(cfg_.trainer.envs) +
                   " env(s), " + std::to_string(trainer_.threads()) + " thread(s))" +
                   (resuming_ ? " from episode " + std::to_string(trainer_.episodes()) : ""));
    if (snap_every_ > 0) {
      std::error_code ec;
      fs::create_directories(dir_ / "snapshots", ec);
      if (ec)
        throw RuntimeError((dir_ / "snapshots").string() + ": cannot create directory: " +
                           ec.message());
    }
  }

  // metrics.csv: a row per finished episode.
  void record(const std::vector<rl::EpisodeStats>& round) {
    for (const auto& st : round) {
      std::vector<std::string> row = {std::to_string(st.episode + 1), std::to_string(st.env_steps),
                                      io::fmt_number(st.ret), std::to_string(st.length),
                                      st.terminated ? "1" : "0"};
      for (size_t i = 0; i < extra_names_.size(); ++i)
        row.push_back(io::fmt_number(i < st.extras_mean.size() ? st.extras_mean[i] : std::nan("")));
      for (double v : {st.critic_loss, st.actor_loss, st.mean_q, st.sigma, st.updates_per_s,
                       rs_.wall_time})
        row.push_back(io::fmt_number(v));
      metrics_->row(row);
      rs_.push(st.ret, st.terminated);
    }
  }

  bool diverged(const std::vector<rl::EpisodeStats>& round) const {
    return !all_finite(td3_) ||
           std::any_of(round.begin(), round.end(), [](const rl::EpisodeStats& s) {
             return std::isinf(s.critic_loss) || std::isinf(s.actor_loss);
           });
  }

  // eval.csv: the deterministic evaluation; best_actor.h5 when it is the best so far.
  void evaluate() {
    const Evaluation e =
        summarise(rl::evaluate(*eval_env_, td3_, cfg_.evaluation.episodes, eval_seed_));
    // The actor changes at the policy_delay-th update; an evaluation of the initial actor
    // (before learning starts) is recorded but cannot become best_actor.h5: a residual actor
    // starts as the user's pass-through and could otherwise win on return alone.
    const bool trained = trainer_.updates() >= cfg_.td3.policy_delay;
    const bool best = trained && e.return_mean > rs_.best_eval;
    if (best) {
      rs_.best_eval = e.return_mean;
      rs_.best_params = td3_.actor().params();
      save_actor_file(rs_.best_params, dir_ / "best_actor.h5");
    }
    std::vector<std::string> row = {std::to_string(trainer_.episodes()),
                                    std::to_string(trainer_.env_steps()),
                                    io::fmt_number(e.return_mean), io::fmt_number(e.return_std),
                                    io::fmt_number(e.collision_rate), io::fmt_number(e.length_mean)};
    for (size_t i = 0; i < extra_names_.size(); ++i) row.push_back(io::fmt_number(extra(e, i)));
    row.push_back(best ? "1" : "0");
    eval_csv_->row(row);
  }

  void snapshot() {
    const int64_t steps = trainer_.env_steps();
    save_actor_file(td3_.actor().params(), dir_ / "snapshots" / snapshot_name(steps));
  }

  void checkpoint() {
    save_checkpoint(ckpt_.string(), {cfg_.resolved_yaml, cfg_.hash, trainer_.episodes()},
                    visitor());
  }

  void report(const std::vector<rl::EpisodeStats>& round, int64_t steps_before, double round_s) {
    ProgressSnapshot snap;
    snap.episode = trainer_.episodes();
    snap.total_episodes = cfg_.trainer.total_episodes;
    snap.total_steps = cfg_.trainer.total_steps;
    snap.env_steps = trainer_.env_steps();
    snap.mean_return10 = rs_.mean_recent_return();
    snap.collision_rate10 = rs_.recent_collision_rate();
    snap.steps_per_s = round_s > 0 ? (trainer_.env_steps() - steps_before) / round_s : 0;
    snap.updates_per_s = round.empty() ? 0 : round.back().updates_per_s;
    progress_.update(snap);
  }

  int stop_diverged() {
    progress_.finish("");
    write_summary("diverged", nullptr);
    std::fprintf(stderr,
                 "cdds: error: training diverged at episode %lld (non-finite loss or weights); "
                 "the last good checkpoint is %s\n",
                 static_cast<long long>(trainer_.episodes()), ckpt_.string().c_str());
    return kExitDiverged;
  }

  int stop_interrupted() {
    checkpoint();
    write_summary("interrupted", nullptr);
    write_curves(dir_);
    progress_.finish("interrupted at episode " + std::to_string(trainer_.episodes()) +
                     "; checkpoint written to " + ckpt_.string() +
                     "; continue with: cdds train --resume " + dir_.string());
    return kExitInterrupted;
  }

  // The end: a final evaluation, the last checkpoint and the exported actors.
  int finish() {
    const Evaluation fin = summarise(rl::evaluate(*eval_env_, td3_, cfg_.evaluation.final_episodes,
                                                  derive_seed(cfg_.seed, 5)));
    if (rs_.best_eval == -std::numeric_limits<double>::infinity()) {
      // No periodic evaluation of a trained actor ran: the final actor is the best known.
      rs_.best_eval = fin.return_mean;
      rs_.best_params = td3_.actor().params();
      save_actor_file(rs_.best_params, dir_ / "best_actor.h5");
    }
    checkpoint();
    save_actor_file(td3_.actor().params(), dir_ / "actor.h5");
    write_summary("ok", &fin);
    write_curves(dir_);
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "done: %lld episodes, %lld env steps in %s; objective (mean return of the last "
                  "10 episodes) %.3f; final evaluation return %.3f +- %.3f, collision rate %.2f",
                  static_cast<long long>(trainer_.episodes()),
                  static_cast<long long>(trainer_.env_steps()),
                  format_duration(rs_.wall_time).c_str(), rs_.mean_recent_return(),
                  fin.return_mean, fin.return_std, fin.collision_rate);
    progress_.finish(msg);
    std::printf("run directory: %s\n", dir_.string().c_str());
    return kExitDone;
  }

  void save_actor_file(const Eigen::VectorXf& params, const fs::path& path) const {
    if (!wheelchair_) return;
    nn::Mlp actor = td3_.actor();
    actor.params() = params;
    deploy::save_actor(path.string(), make_actor_model(actor, cfg_, opt_.git_revision));
  }

  void write_summary(const std::string& status, const Evaluation* final_eval) const {
    io::JsonObject s;
    s.string("status", status)
        .number("objective", rs_.mean_recent_return())
        .integer("episodes", trainer_.episodes())
        .integer("env_steps", trainer_.env_steps())
        .number("wall_time_s", rs_.wall_time)
        .string("config_hash", cfg_.hash)
        .string("git_revision", opt_.git_revision)
        .string("instruction_set", opt_.instruction_set);
    if (final_eval) {
      io::JsonObject fe;
      fe.number("return_mean", final_eval->return_mean)
          .number("return_std", final_eval->return_std)
          .number("collision_rate", final_eval->collision_rate);
      for (size_t i = 0; i < extra_names_.size(); ++i)
        fe.number(extra_names_[i], extra(*final_eval, i));
      fe.integer("episodes", final_eval->episodes);
      s.object("final_eval", fe);
    }
    s.number("best_eval_return", rs_.best_eval);
    io::write_text_atomic((dir_ / "summary.json").string(), s.dump());
  }

  const TrainOptions& opt_;
  const fs::path dir_;
  const RunConfig cfg_;
  const bool resuming_;
  rl::Td3 td3_;
  rl::ReplayBuffer buffer_;
  rl::Trainer trainer_;
  std::unique_ptr<env::Env> eval_env_;
  const uint64_t eval_seed_;
  const std::vector<std::string> extra_names_;
  const fs::path ckpt_;
  const bool wheelchair_;
  const int64_t snap_every_;  // 0: no snapshots (and none for Pendulum)
  RunState rs_;
  std::unique_ptr<io::CsvWriter> metrics_, eval_csv_;
  Progress progress_;
};

}  // namespace

int run_training(const TrainOptions& opt) {
  TrainingRun run(opt, open_run_dir(opt));
  return run.run();
}

}  // namespace cdds::train
