// cdds bench td3: TD3 training iterations per second (sample a batch + one update) on random
// data, the achieved GFLOP/s (2 x the multiply-adds Td3::iteration_macs counts) and their share
// of the machine's fp32 peak as a large sgemm on the same threads measures it; --profile splits
// an iteration into its phases.
// cdds bench pendulum: one seeded TD3 training run on Pendulum-v1 through the Trainer, then a
// deterministic evaluation (tools/bench_pendulum_zoo.sh runs it for several seeds).
#include <dlfcn.h>
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"
#include "cdds/env/pendulum.hpp"
#include "cdds/train/run_config.hpp"
#include "cdds/io/yaml_reader.hpp"
#include "cdds/nn/ordered_gemm.hpp"
#include "cdds/rl/trainer.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

struct BenchTd3Options {
  std::string preset = "paper";  // network preset: paper | small; default paper
  std::vector<int> hidden;       // hidden layers of actor and critics, replacing the preset's
  std::string products = "eigen";  // networks.products: eigen | ordered; default eigen
  int obs_dim = 25;              // observation size; default 25 (21 bins + 4 speeds)
  int batch = 256;               // batch size; default 256
  int iters = 100;               // timed iterations per run; default 100
  int runs = 5;                  // runs; the summary is their median; default 5
  int threads = 0;               // Eigen threads; 0 = every core OpenMP offers; default 0
  uint64_t seed = 1;             // weights and data; default 1
  bool profile = false;          // per-phase times
  int peak_n = 2048;             // the peak's sgemm size (n x n x n); 0 = no peak; default 2048
  int64_t fill = 10000;          // transitions in the replay buffer sampled from; default 10,000
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// OpenBLAS reads OPENBLAS_CORETYPE (which names its kernel instead of the one it would pick for
// the CPU) and OPENBLAS_L2_SIZE when it is loaded and initialised. Some machines set both as a
// guard for old builds (OPENBLAS_CORETYPE=Haswell runs AVX2 kernels on an AVX-512 CPU), which
// would hold the peak back; they are unset while OpenBLAS is loaded and used here, and put back
// afterwards, so nothing else cdds measures sees a changed environment.
constexpr const char* kOpenBlasGuards[] = {"OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"};

class OpenBlasGuardsUnset {
 public:
  OpenBlasGuardsUnset() {
    for (const char* name : kOpenBlasGuards) {
      if (const char* v = std::getenv(name)) {
        saved_.emplace_back(name, v);
        unsetenv(name);
      }
    }
  }
  ~OpenBlasGuardsUnset() {
    for (const auto& [name, value] : saved_) setenv(name.c_str(), value.c_str(), 1);
  }
  OpenBlasGuardsUnset(const OpenBlasGuardsUnset&) = delete;
  OpenBlasGuardsUnset& operator=(const OpenBlasGuardsUnset&) = delete;
  // "OPENBLAS_CORETYPE=Haswell OPENBLAS_L2_SIZE=512", or "" if neither was set.
  std::string described() const {
    std::string d;
    for (const auto& [name, value] : saved_) d += (d.empty() ? "" : " ") + name + "=" + value;
    return d;
  }

 private:
  std::vector<std::pair<std::string, std::string>> saved_;
};

// The fp32 GFLOP/s of an n x n x n sgemm on `threads` threads, median of 5 after one warm-up:
// what the machine's cores reach on the largest, best-blocked product. OpenBLAS's where its
// library can be loaded (libopenblas-dev; its kernels are picked for the CPU at run time, with
// OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset while it loads and runs), else Eigen's, which the
// x86-64-v3 build fixes at AVX2 even on an AVX-512 CPU. `source` names the one used, OpenBLAS
// with the kernel (core) it chose; `note` says what was unset, or that OpenBLAS was already
// loaded (its core then chosen with the environment the process started with).
double sgemm_gflops(int n, int threads, std::string* source, std::string* note) {
  using Sgemm = void (*)(int, int, int, int, int, int, float, const float*, int, const float*, int,
                         float, float*, int);
  using SetThreads = void (*)(int);
  using CoreName = const char* (*)();
  OpenBlasGuardsUnset guards;
  const bool loaded_before = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_NOLOAD) != nullptr;
  void* blas = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_LOCAL);
  Sgemm sgemm = blas != nullptr ? reinterpret_cast<Sgemm>(dlsym(blas, "cblas_sgemm")) : nullptr;
  auto set_threads = blas != nullptr
                         ? reinterpret_cast<SetThreads>(dlsym(blas, "openblas_set_num_threads"))
                         : nullptr;
  auto core_name = blas != nullptr
                       ? reinterpret_cast<CoreName>(dlsym(blas, "openblas_get_corename"))
                       : nullptr;
  note->clear();
  if (sgemm != nullptr && set_threads != nullptr) {
    set_threads(threads);
    const char* core = core_name != nullptr ? core_name() : nullptr;
    *source = std::string("OpenBLAS ") + (core != nullptr ? core : "(core unknown)");
    if (loaded_before)
      *note = "OpenBLAS was loaded before the peak, its core chosen in the starting environment";
    else if (!guards.described().empty())
      *note = guards.described() + " unset for OpenBLAS";
  } else {
    sgemm = nullptr;
    Eigen::setNbThreads(threads);
    *source = "Eigen";
  }
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  std::vector<double> rates;
  for (int r = 0; r < 6; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kColMajor = 102, kNoTrans = 111;  // CBLAS's enums
    if (sgemm != nullptr)
      sgemm(kColMajor, kNoTrans, kNoTrans, n, n, n, 1.f, a.data(), n, b.data(), n, 0.f, c.data(),
            n);
    else
      c.noalias() = a * b;
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) rates.push_back(2.0 * n * double(n) * n / sec / 1e9);
  }
  return median(rates);
}

// The FMA units' rate as the ordered products reach it: a 64 x 6 x 256 product, whose operands
// stay in L1, on `threads` threads at once, median of 3 runs of 20,000. A large sgemm may not
// have the CPU's widest kernel (Eigen's, without OpenBLAS, is AVX2 in the x86-64-v3 build).
double ordered_kernel_gflops(int threads) {
  constexpr int m = 64, n = 6, k = 256, reps = 20000;
  std::vector<double> rates;
  for (int run = 0; run < 3; ++run) {
    double seconds = 0;
#pragma omp parallel num_threads(threads) reduction(max : seconds)
    {
      std::vector<float> a(m * k, 1e-3f), b(k * n, 1e-3f), c(m * n);
#pragma omp barrier
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r)
        nn::ordered_gemm(m, n, k, a.data(), m, b.data(), 1, k, c.data(), m, r > 0);
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    rates.push_back(2.0 * m * n * k * double(reps) * threads / seconds / 1e9);
  }
  return median(rates);
}

rl::NetworksConfig bench_networks(const BenchTd3Options& o, int act_dim) {
  rl::NetworksConfig nets = rl::network_preset(o.preset, o.obs_dim, act_dim);
  nn::parse_products(o.products, nets.actor.products);
  nets.critic.products = nets.actor.products;
  if (o.hidden.empty()) return nets;
  // As a `networks:` section with both hidden lists replaced, so that the layers are built (and
  // the critic's action input placed) exactly as a training config would build them.
  std::string list;
  for (int h : o.hidden) {
    if (h < 1 || h > 65536) throw InputError("--hidden: layer sizes must be in [1, 65536]");
    list += (list.empty() ? "" : ",") + std::to_string(h);
  }
  io::YamlDoc doc = io::YamlDoc::from_string("{}", "--hidden");
  doc.apply_override("preset=" + o.preset);
  doc.apply_override("actor.hidden=[" + list + "]");
  doc.apply_override("critic.hidden=[" + list + "]");
  doc.apply_override("products=" + o.products);
  io::MapReader root(doc, doc.root(), "");
  return rl::parse_networks(root, o.obs_dim, act_dim);
}

void run_bench_td3(const BenchTd3Options& o) {
  const int obs_dim = o.obs_dim, act_dim = 2;
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  Eigen::setNbThreads(threads);
  const rl::NetworksConfig nets = bench_networks(o, act_dim);
  rl::Td3Config cfg;
  cfg.batch_size = o.batch;
  rl::Td3 td3(cfg, nets, obs_dim, act_dim, o.seed);
  const int64_t fill = std::max<int64_t>(o.fill, o.batch);
  rl::ReplayBuffer buf(obs_dim, act_dim, fill, derive_seed(o.seed, 7));
  Rng rng(derive_seed(o.seed, 8));
  Eigen::VectorXf s(obs_dim), a(act_dim), s2(obs_dim);
  for (int64_t t = 0; t < fill; ++t) {
    for (int i = 0; i < obs_dim; ++i) s[i] = float(rng.uniform(0.0, 1.0));
    for (int i = 0; i < act_dim; ++i) a[i] = float(rng.uniform(-1.0, 1.0));
    for (int i = 0; i < obs_dim; ++i) s2[i] = float(rng.uniform(0.0, 1.0));
    buf.add(s, a, float(rng.uniform(-1.0, 1.0)), s2, rng.uniform() < 0.01, false);
  }
  for (int w = 0; w < 4; ++w) td3.update(buf);  // warm-up: sizes every workspace
  const double flop_per_iter = 2.0 * double(rl::Td3::iteration_macs(nets, cfg.policy_delay, o.batch));
  std::printf("bench td3: preset %s%s, obs %d, batch %d, %d threads, %d x %d iterations, "
              "%lld transitions in the buffer\n",
              o.preset.c_str(), o.hidden.empty() ? "" : " with --hidden", obs_dim, o.batch,
              threads, o.runs, o.iters, static_cast<long long>(fill));
  std::printf("  actor  %s\n  critic %s (x2)\n", nets.actor.describe().c_str(),
              nets.critic.describe().c_str());
  std::printf("  products %s%s\n", o.products.c_str(),
              o.products == "ordered" ? (std::string(" on ") + nn::ordered_gemm_isa()).c_str() : "");
  std::printf("  %.3f GFLOP per iteration (critic step every iteration, actor step every %d)\n",
              flop_per_iter / 1e9, cfg.policy_delay);
  std::vector<double> rates;
  rl::Td3Profile prof;
  if (o.profile) td3.set_profile(&prof);
  for (int r = 0; r < o.runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < o.iters; ++i) td3.update(buf);  // as the trainer: sample and update
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(o.iters / sec);
    std::printf("  run %d: %8.2f it/s  %7.1f GFLOP/s\n", r + 1, rates.back(),
                rates.back() * flop_per_iter / 1e9);
  }
  td3.set_profile(nullptr);
  const double med = median(rates);
  const double gflops = med * flop_per_iter / 1e9;
  std::printf("median: %.2f it/s, %.1f GFLOP/s\n", med, gflops);
  if (o.profile) {
    const double per = 1e6 / static_cast<double>(prof.updates);  // us per iteration
    const double total = prof.sampling + prof.target + prof.critic + prof.critic_adam + prof.actor +
                         prof.actor_adam;
    std::printf("profile (us per iteration, all runs, thread 0's time; the actor phases averaged "
                "over every iteration, %lld of %lld ran them):\n",
                static_cast<long long>(prof.actor_updates), static_cast<long long>(prof.updates));
    for (const auto& [name, t] : std::vector<std::pair<const char*, double>>{
             {"sampling", prof.sampling},
             {"target (actor' and twin Q')", prof.target},
             {"critics forward and backward", prof.critic},
             {"critics clip and Adam", prof.critic_adam},
             {"actor through Q1", prof.actor},
             {"actor Adam and soft updates", prof.actor_adam}}) {
      std::printf("  %-30s %9.1f  %5.1f %%\n", name, t * per, 100.0 * t / total);
    }
  }
  if (o.peak_n > 0) {
    std::string source, note;
    const double sgemm = sgemm_gflops(o.peak_n, threads, &source, &note);
    const double kernel = ordered_kernel_gflops(threads);
    if (!note.empty()) std::printf("  (%s)\n", note.c_str());
    std::printf("peak: %d^3 sgemm (%s) on %d threads %.1f GFLOP/s, ordered_gemm in L1 (%s) "
                "%.1f GFLOP/s; this is %.0f %% of the sgemm, %.0f %% of the higher\n",
                o.peak_n, source.c_str(), threads, sgemm, nn::ordered_gemm_isa(), kernel,
                100.0 * gflops / sgemm, 100.0 * gflops / std::max(sgemm, kernel));
  }
}

struct BenchPendulumOptions {
  std::string config;            // YAML with td3:, networks:, train: sections; default none
  std::vector<std::string> sets; // --set key=value overrides
  uint64_t seed = 1;             // run seed; default 1 (or the config's)
  bool has_seed = false;         // --seed given
  int eval_episodes = 10;        // deterministic evaluation episodes; default 10
};

void run_bench_pendulum(const BenchPendulumOptions& o) {
  // A config file is read as `cdds train` reads it (every section, strict), and must be a
  // Pendulum run; without one, the defaults of td3:, networks: and train:.
  rl::Td3Config tc;
  rl::NetworksConfig nets;
  rl::TrainerConfig trc;
  uint64_t seed = o.seed;
  if (!o.config.empty()) {
    const train::RunConfig cfg = train::load_run_config(o.config, o.sets);
    if (cfg.env_type != train::EnvType::kPendulum)
      throw InputError(o.config + ": env.type: bench pendulum needs a pendulum config");
    tc = cfg.td3;
    nets = cfg.networks;
    trc = cfg.trainer;
    if (!o.has_seed) seed = cfg.seed;
  } else {
    io::YamlDoc doc = io::YamlDoc::from_string("{}", "(defaults)");
    for (const auto& s : o.sets) doc.apply_override(s);
    io::MapReader root(doc, doc.root(), "");
    io::MapReader td3_r = root.map("td3");
    tc = rl::parse_td3(td3_r);
    io::MapReader net_r = root.map("networks");
    nets = rl::parse_networks(net_r, 3, 1);
    io::MapReader train_r = root.map("train");
    trc = rl::parse_trainer(train_r);
    root.finish();
  }
  if (trc.total_steps <= 0) throw InputError("train.total_steps: must be > 0 for bench pendulum");

  const auto t0 = std::chrono::steady_clock::now();
  rl::Td3 td3(tc, nets, 3, 1, derive_seed(seed, 0));
  rl::ReplayBuffer buf(3, 1, trc.buffer_capacity, derive_seed(seed, 1));
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < trc.envs; ++i) envs.push_back(std::make_unique<env::Pendulum>());
  rl::Trainer trainer(trc, std::move(envs), td3, buf, derive_seed(seed, 2));
  while (!trainer.finished()) trainer.run_round();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  env::Pendulum eval_env;
  const rl::EvalResult ev =
      rl::evaluate(eval_env, td3, o.eval_episodes, derive_seed(seed, 1000));
  double var = 0;
  for (double r : ev.returns) var += (r - ev.mean_return) * (r - ev.mean_return);
  var /= std::max<size_t>(1, ev.returns.size() - 1);
  std::printf("seed %llu: steps %lld updates %lld time %.1f s eval_mean %.1f eval_std %.1f\n",
              static_cast<unsigned long long>(seed), static_cast<long long>(trainer.env_steps()),
              static_cast<long long>(trainer.updates()), sec, ev.mean_return, std::sqrt(var));
}

}  // namespace

void register_bench_td3(CLI::App& bench) {
  auto o = std::make_shared<BenchTd3Options>();
  CLI::App* c = bench.add_subcommand("td3", "TD3 training iterations per second and GFLOP/s");
  c->add_option("--preset", o->preset, "Network preset")
      ->check(CLI::IsMember({"paper", "small"}))
      ->capture_default_str();
  c->add_option("--batch", o->batch, "Batch size")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  c->add_option("--iters", o->iters, "Timed iterations per run")->check(CLI::Range(1, 1 << 24))->capture_default_str();
  c->add_option("--runs", o->runs, "Runs (the summary is their median)")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--threads", o->threads, "Eigen threads (0 = all cores)")->check(CLI::Range(0, 1024))->capture_default_str();
  c->add_option("--seed", o->seed, "Seed")->capture_default_str();
  c->add_option("--hidden", o->hidden, "Hidden layers of actor and critics, e.g. 128,128")
      ->delimiter(',');
  c->add_option("--obs-dim", o->obs_dim, "Observation size")
      ->check(CLI::Range(1, 65536))
      ->capture_default_str();
  c->add_option("--products", o->products, "How the products are summed (networks.products)")
      ->check(CLI::IsMember({"eigen", "ordered"}))
      ->capture_default_str();
  c->add_flag("--profile", o->profile, "Per-phase time of an iteration");
  c->add_option("--fill", o->fill,
                 "Transitions in the replay buffer (training's 1,000,000 misses the caches)")
      ->check(CLI::Range(int64_t(1), int64_t(1) << 24))
      ->capture_default_str();
  c->add_option("--peak-n", o->peak_n, "Size of the sgemm measuring the fp32 peak (0 = none)")
      ->check(CLI::Range(0, 16384))
      ->capture_default_str();
  c->callback([o] { run_bench_td3(*o); });

  auto p = std::make_shared<BenchPendulumOptions>();
  CLI::App* d = bench.add_subcommand(
      "pendulum", "Train TD3 on Pendulum-v1 with one seed, then evaluate deterministically");
  d->add_option("--config", p->config, "A Pendulum training config, as cdds train takes it")
      ->check(CLI::ExistingFile);
  d->add_option("--set", p->sets, "Override a config key (key.path=value)");
  d->add_option("--seed", p->seed, "Seed")->capture_default_str();
  d->add_option("--eval-episodes", p->eval_episodes, "Evaluation episodes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  d->callback([p, d] {
    p->has_seed = d->count("--seed") > 0;
    run_bench_pendulum(*p);
  });
}

}  // namespace cdds::cli
