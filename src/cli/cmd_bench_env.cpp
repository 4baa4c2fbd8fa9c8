// cdds bench env: wheelchair environment steps per second, one thread and all cores (one
// environment per thread, OpenMP), random actions, episodes reset when they end (resets count
// in the time). Prints the median of several runs. `--people 0,5,10,20` repeats the single-thread
// run with that many people added to the world (walking back and forth between free points drawn
// from a fixed seed, yielding to the chair), each count's runs alternating with the others', and
// prints each rate, in steps per CPU-second of the thread (what it waited for a shared CPU left
// out), as a share of the rate without people.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"
#include "cdds/env/wheelchair_env.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

struct BenchEnvOptions {
  std::string world = "worlds/maze_10x10.yaml";
  std::vector<std::string> overrides;
  long steps = 20000;
  int threads = 0;
  int repeats = 5;
  uint64_t seed = 1;
  std::vector<int> people;  // --people: counts to compare (empty: the plain benchmark)
};

// A free point of the world, at least `margin` m from every obstacle (points around it tested).
sim::Vec2 free_point(const sim::WorldSpec& w, Rng& rng, double margin) {
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const sim::Vec2 p{rng.uniform(margin, w.width - margin), rng.uniform(margin, w.height - margin)};
    bool ok = !w.point_in_obstacle(p);
    for (int k = 0; ok && k < 8; ++k)
      ok = !w.point_in_obstacle({p.x + margin * std::cos(k * M_PI / 4), p.y + margin * std::sin(k * M_PI / 4)});
    if (ok) return p;
  }
  throw InputError("--people: no free place for a person in " + w.file);
}

// The config with `count` people added to each of its worlds.
std::shared_ptr<const env::WheelchairEnvConfig> with_people(const env::WheelchairEnvConfig& base,
                                                            int count) {
  auto cfg = std::make_shared<env::WheelchairEnvConfig>(base);
  Rng rng(0x9e09);
  for (env::WorldChoice& choice : cfg->worlds) {
    sim::WorldSpec w = *choice.spec;
    for (int i = 0; i < count; ++i) {
      sim::PersonSpec p;
      p.name = "bench" + std::to_string(i);
      p.route = {{free_point(w, rng, 0.4), 0}, {free_point(w, rng, 0.4), 0}};
      p.mode = sim::RouteMode::kBack;
      w.people.people.push_back(p);
    }
    choice.spec = std::make_shared<const sim::WorldSpec>(std::move(w));
  }
  return cfg;
}

std::string find_world(const std::string& path) {
  if (std::ifstream(path)) return path;
  const std::string alt = std::string(CDDS_SOURCE_DIR) + "/" + path;
  if (path[0] != '/' && std::ifstream(alt)) return alt;
  throw InputError("--world: cannot open \"" + path + "\"");
}

double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct RunResult {
  double wall_rate = 0;  // steps/s, all threads together, wall clock
  double cpu_rate = 0;   // steps per CPU-second of one thread (mean over threads)
};

// `threads` environments each stepping `steps` times.
RunResult run_once(const std::shared_ptr<const env::WheelchairEnvConfig>& cfg, int threads,
                   long steps, uint64_t seed) {
  double t0 = 0, t1 = 0, cpu = 0;
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    env::WheelchairEnv e(cfg);
    Rng rng(derive_seed(seed, tid));
    env::Vec action(2);
    uint64_t episode = 0;
    e.reset(derive_seed(seed + 1000, tid * 100000 + episode++));
#pragma omp barrier
#pragma omp master
    t0 = omp_get_wtime();
    const double c0 = thread_cpu_seconds();
    for (long i = 0; i < steps; ++i) {
      action[0] = static_cast<float>(rng.uniform(-1.0, 1.0));
      action[1] = static_cast<float>(rng.uniform(-1.0, 1.0));
      const env::StepResult r = e.step(action);
      if (r.terminated || r.truncated) e.reset(derive_seed(seed + 1000, tid * 100000 + episode++));
    }
    const double c1 = thread_cpu_seconds();
#pragma omp atomic
    cpu += c1 - c0;
#pragma omp barrier
#pragma omp master
    t1 = omp_get_wtime();
  }
  return {static_cast<double>(steps) * threads / (t1 - t0), static_cast<double>(steps) * threads / cpu};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// --people: single-thread rates with each count of people, the counts alternating run by run.
void run_people(const std::shared_ptr<const env::WheelchairEnvConfig>& base,
                const BenchEnvOptions& o) {
  std::printf("world %s, %d beams, %d substeps, %ld steps per run, one thread, median of %d "
              "runs, the counts alternating\n",
              base->worlds[0].spec->name.c_str(), base->lidar->beams, base->chair->substeps,
              o.steps, o.repeats);
  std::vector<std::shared_ptr<const env::WheelchairEnvConfig>> cfgs;
  for (const int n : o.people) cfgs.push_back(with_people(*base, n));
  std::vector<std::vector<double>> rates(cfgs.size());
  for (int k = 0; k < o.repeats; ++k)
    for (size_t i = 0; i < cfgs.size(); ++i)
      rates[i].push_back(run_once(cfgs[i], 1, o.steps, o.seed + k).cpu_rate);
  double without = 0;
  for (size_t i = 0; i < cfgs.size(); ++i)
    if (o.people[i] == 0) without = median(rates[i]);
  for (size_t i = 0; i < cfgs.size(); ++i) {
    const double m = median(rates[i]);
    std::printf("people %d: %.0f steps per CPU-second (%.2f us/step)", o.people[i], m, 1e6 / m);
    if (without > 0) std::printf(", %.2f of the rate without people", m / without);
    std::printf("\n");
  }
}

void run(const BenchEnvOptions& o) {
  auto cfg = std::make_shared<const env::WheelchairEnvConfig>(
      env::default_wheelchair_env(find_world(o.world), o.overrides));
  if (!o.people.empty()) return run_people(cfg, o);
  const int all = o.threads > 0 ? o.threads : omp_get_num_procs();
  std::printf("world %s, %d beams, %d substeps, %ld steps per thread per run, median of %d runs\n",
              cfg->worlds[0].spec->name.c_str(), cfg->lidar->beams, cfg->chair->substeps, o.steps,
              o.repeats);
  std::vector<int> counts{1};
  if (all > 1) counts.push_back(all);
  double single = 0;
  for (int t : counts) {
    std::vector<double> wall, cpu;
    for (int k = 0; k < o.repeats; ++k) {
      const RunResult r = run_once(cfg, t, o.steps, o.seed + k);
      wall.push_back(r.wall_rate);
      cpu.push_back(r.cpu_rate);
    }
    const double m = median(wall);
    if (t == 1) single = m;
    std::printf("threads %d: %.0f steps/s wall clock (%.2f us/step/thread)", t, m, 1e6 * t / m);
    if (t > 1) std::printf(", %.2fx the single thread", m / single);
    // CPU time per thread excludes time the thread waited for the CPU on a shared machine.
    std::printf("; %.0f steps per CPU-second per thread\n", median(cpu));
  }
}

}  // namespace

void register_bench_env(CLI::App& bench) {
  auto o = std::make_shared<BenchEnvOptions>();
  CLI::App* c = bench.add_subcommand("env", "Wheelchair environment steps per second");
  c->add_option("--world", o->world, "World file")->capture_default_str();
  c->add_option("--set", o->overrides, "World override key.path=value (repeatable)");
  c->add_option("--steps", o->steps, "Steps per thread per run")->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--threads", o->threads, "Threads for the parallel run (0 = all cores)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--repeats", o->repeats, "Runs per configuration (median reported)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--seed", o->seed, "Base seed")->capture_default_str();
  c->add_option("--people", o->people, "People counts to compare, e.g. 0,5,10,20")
      ->delimiter(',')->check(CLI::Range(0, 1000));
  c->callback([o] { run(*o); });
}

}  // namespace cdds::cli
