// TD3: loss gradients against finite differences (double), the target on a hand-made batch,
// policy delay, soft updates, determinism, no allocation per update.
#include "cdds/rl/td3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"

using cdds::Rng;
using cdds::nn::Activation;
using cdds::nn::MlpCache;
using cdds::nn::MlpSpec;
using cdds::nn::MlpT;
using cdds::rl::Batch;
using cdds::rl::LossWork;
using cdds::rl::NetworksConfig;
using cdds::rl::ReplayBuffer;
using cdds::rl::Td3;
using cdds::rl::Td3Config;
using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

namespace {

Md random_matrix(Rng& rng, int r, int c, double lo = -1, double hi = 1) {
  Md m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = rng.uniform(lo, hi);
  return m;
}

double rel_error(const Vd& a, const Vd& b) {
  return (a - b).norm() / std::max({a.norm(), b.norm(), 1e-12});
}

template <class F>
Vd numeric_grad(MlpT<double>& net, F loss) {
  const double h = 1e-6;
  Vd g(net.params().size());
  for (Eigen::Index k = 0; k < g.size(); ++k) {
    const double keep = net.params()[k];
    net.params()[k] = keep + h;
    const double lp = loss();
    net.params()[k] = keep - h;
    const double lm = loss();
    net.params()[k] = keep;
    g[k] = (lp - lm) / (2 * h);
  }
  return g;
}

NetworksConfig tiny_nets(int obs, int act, int action_layer) {
  NetworksConfig n = cdds::rl::network_preset("small", obs, act);
  n.actor.sizes = {obs, 6, 5, act};
  n.actor.activations = {Activation::kRelu, Activation::kRelu, Activation::kTanh};
  n.critic.sizes = {obs, 7, 6, 1};
  n.critic.activations = {Activation::kRelu, Activation::kRelu, Activation::kIdentity};
  n.critic.side_layer = action_layer;
  return n;
}

Batch random_batch(Rng& rng, int obs, int act, int n) {
  Batch b;
  b.obs = random_matrix(rng, obs, n).cast<float>();
  b.act = random_matrix(rng, act, n).cast<float>();
  b.next_obs = random_matrix(rng, obs, n).cast<float>();
  b.reward = random_matrix(rng, 1, n).cast<float>();
  b.not_done = Eigen::RowVectorXf::Ones(n);
  return b;
}

}  // namespace

TEST(Td3Losses, CriticLossGradientMatchesFiniteDifferences) {
  for (int layer : {0, 1}) {
    const NetworksConfig nets = tiny_nets(4, 2, layer);
    Rng rng(11 + layer);
    MlpT<double> q1(nets.critic), q2(nets.critic);
    q1.init(rng);
    q2.init(rng);
    const Md obs = random_matrix(rng, 4, 6), act = random_matrix(rng, 2, 6);
    const Eigen::Matrix<double, 1, Eigen::Dynamic> y = random_matrix(rng, 1, 6);
    LossWork<double> w;
    cdds::rl::critic_loss_backward<double>(q1, q2, obs, act, y, w, nullptr);
    const Vd g1 = q1.grads(), g2 = q2.grads();
    auto loss = [&] {
      LossWork<double> w2;
      return cdds::rl::critic_loss_backward<double>(q1, q2, obs, act, y, w2, nullptr);
    };
    EXPECT_LT(rel_error(g1, numeric_grad(q1, loss)), 1e-5);
    EXPECT_LT(rel_error(g2, numeric_grad(q2, loss)), 1e-5);
  }
}

TEST(Td3Losses, ActorLossGradientMatchesFiniteDifferences) {
  for (int layer : {0, 1}) {
    const NetworksConfig nets = tiny_nets(4, 2, layer);
    Rng rng(21 + layer);
    MlpT<double> actor(nets.actor), q1(nets.critic);
    actor.init(rng);
    q1.init(rng);
    const Md obs = random_matrix(rng, 4, 6);
    LossWork<double> w;
    cdds::rl::actor_loss_backward(actor, q1, obs, w);
    const Vd g = actor.grads();
    auto loss = [&] {
      LossWork<double> w2;
      return cdds::rl::actor_loss_backward(actor, q1, obs, w2);
    };
    EXPECT_LT(rel_error(g, numeric_grad(actor, loss)), 1e-5);
  }
}

// The target of a Td3 without smoothing noise (gamma 0.9, the given target_min_weight) on a
// fixed batch of 4 transitions, and the target networks' outputs recomputed by hand from the
// public target networks.
struct TargetCase {
  Batch b;
  Eigen::Matrix<float, 1, Eigen::Dynamic> y;
  Eigen::MatrixXf a, q1, q2, last_target_action;
};
TargetCase target_case(double target_min_weight, const Eigen::Vector4f& not_done) {
  Td3Config cfg;
  cfg.target_noise = 0;  // no smoothing: the target action is the target actor's
  cfg.gamma = 0.9;
  cfg.target_min_weight = target_min_weight;
  const NetworksConfig nets = tiny_nets(3, 1, 0);
  Td3 td3(cfg, nets, 3, 1, 5);
  Rng rng(1);
  TargetCase c;
  c.b = random_batch(rng, 3, 1, 4);
  c.b.reward << 1.f, -2.f, 0.5f, 3.f;
  c.b.not_done = not_done.transpose();
  td3.compute_target(c.b, c.y);
  c.last_target_action = td3.last_target_action();
  MlpCache ca, c1, c2;
  c.a = td3.actor_target().forward(c.b.next_obs, nullptr, ca);
  c.q1 = td3.critic1_target().forward(c.b.next_obs, &c.a, c1);
  c.q2 = td3.critic2_target().forward(c.b.next_obs, &c.a, c2);
  return c;
}

TEST(Td3, TargetIsClippedDoubleQWithNotDone) {
  const TargetCase c = target_case(1.0, Eigen::Vector4f(1.f, 0.f, 1.f, 0.f));
  EXPECT_LT((c.last_target_action - c.a).cwiseAbs().maxCoeff(), 1e-6f);
  bool took_q1 = false, took_q2 = false;
  for (int j = 0; j < 4; ++j) {
    const float m = std::min(c.q1(0, j), c.q2(0, j));
    took_q1 |= c.q1(0, j) < c.q2(0, j);
    took_q2 |= c.q2(0, j) < c.q1(0, j);
    EXPECT_NEAR(c.y[j], c.b.reward[j] + 0.9f * c.b.not_done[j] * m, 1e-6f) << j;
    // bit for bit the expression TD3's reference computes
    EXPECT_EQ(c.y[j], c.b.reward[j] + (c.b.not_done[j] * 0.9f) * m) << j;
  }
  EXPECT_TRUE(took_q1 || took_q2);
  EXPECT_EQ(c.y[1], -2.f);  // terminal: no bootstrap
  EXPECT_EQ(c.y[3], 3.f);
}

TEST(Td3, TargetMinWeightBlendsTheMinAndTheMaxOfTheTwinTargets) {
  const TargetCase c = target_case(0.75, Eigen::Vector4f(1.f, 0.f, 1.f, 1.f));
  for (int j = 0; j < 4; ++j) {
    const float lo = std::min(c.q1(0, j), c.q2(0, j)), hi = std::max(c.q1(0, j), c.q2(0, j));
    ASSERT_GT(hi - lo, 1e-4f) << j;  // the twins disagree, so the weight shows
    EXPECT_NEAR(c.y[j], c.b.reward[j] + 0.9f * c.b.not_done[j] * (0.75f * lo + 0.25f * hi),
                1e-6f) << j;
  }
  EXPECT_EQ(c.y[1], -2.f);  // terminal: no bootstrap
}

TEST(Td3, TargetNoiseIsClippedAndTheActionStaysInRange) {
  Td3Config cfg;
  cfg.target_noise = 5.0;  // huge: almost every draw hits the clip
  cfg.noise_clip = 0.3;
  Td3 td3(cfg, tiny_nets(3, 2, 0), 3, 2, 5);
  Rng rng(2);
  const Batch b = random_batch(rng, 3, 2, 200);
  Eigen::Matrix<float, 1, Eigen::Dynamic> y;
  td3.compute_target(b, y);
  MlpCache ca;
  const Eigen::MatrixXf a = td3.actor_target().forward(b.next_obs, nullptr, ca);
  const Eigen::MatrixXf& t = td3.last_target_action();
  EXPECT_LE(t.cwiseAbs().maxCoeff(), 1.f);
  int at_clip = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const float d = t.data()[k] - a.data()[k];
    EXPECT_LE(std::abs(d), 0.3f + 1e-6f);
    if (std::abs(std::abs(d) - 0.3f) < 1e-6f) ++at_clip;
  }
  EXPECT_GT(at_clip, t.size() / 2);
}

TEST(Td3, PolicyDelayAndSoftUpdates) {
  Td3Config cfg;
  cfg.policy_delay = 2;
  cfg.tau = 0.25;
  Td3 td3(cfg, tiny_nets(3, 1, 1), 3, 1, 9);
  Rng rng(3);
  const Batch b = random_batch(rng, 3, 1, 16);
  const Eigen::VectorXf actor0 = td3.actor().params(), q10 = td3.critic1().params();
  const Eigen::VectorXf ta0 = td3.actor_target().params(), tq10 = td3.critic1_target().params();
  EXPECT_EQ(actor0, ta0);  // targets start as copies

  auto s1 = td3.update(b);
  EXPECT_FALSE(s1.actor_updated);
  EXPECT_TRUE(std::isnan(s1.actor_loss));
  EXPECT_EQ(td3.actor().params(), actor0);          // no actor step on iteration 1
  EXPECT_EQ(td3.actor_target().params(), ta0);      // nor soft updates
  EXPECT_EQ(td3.critic1_target().params(), tq10);
  EXPECT_NE(td3.critic1().params(), q10);           // the critics learn every iteration
  const Eigen::VectorXf q2_before = td3.critic2().params();

  auto s2 = td3.update(b);
  EXPECT_TRUE(s2.actor_updated);
  EXPECT_FALSE(std::isnan(s2.actor_loss));
  EXPECT_NE(td3.actor().params(), actor0);
  const Eigen::VectorXf expect_ta = 0.25f * td3.actor().params() + 0.75f * ta0;
  const Eigen::VectorXf expect_tq1 = 0.25f * td3.critic1().params() + 0.75f * tq10;
  EXPECT_LT((td3.actor_target().params() - expect_ta).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((td3.critic1_target().params() - expect_tq1).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_NE(td3.critic2().params(), q2_before);
  EXPECT_EQ(td3.iterations(), 2);
}

TEST(Td3, SameSeedOneThreadGivesBitIdenticalWeights) {
  Eigen::setNbThreads(1);
  auto run = [](uint64_t seed) {
    Td3Config cfg;
    cfg.batch_size = 32;
    const NetworksConfig nets = cdds::rl::network_preset("small", 5, 2);
    Td3 td3(cfg, nets, 5, 2, seed);
    ReplayBuffer buf(5, 2, 1000, seed + 1);
    Rng rng(seed + 2);
    for (int t = 0; t < 300; ++t) {
      const Eigen::VectorXf o = random_matrix(rng, 5, 1).cast<float>();
      const Eigen::VectorXf a = random_matrix(rng, 2, 1).cast<float>();
      buf.add(o, a, float(rng.uniform()), o * 0.9f, t % 50 == 49, false);
    }
    Batch b;
    for (int u = 0; u < 25; ++u) {
      buf.sample(cfg.batch_size, b);
      td3.update(b);
    }
    return td3.actor().params();
  };
  const Eigen::VectorXf a = run(1), b = run(1), c = run(2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(float) * a.size()), 0);
  EXPECT_NE(std::memcmp(a.data(), c.data(), sizeof(float) * a.size()), 0);
}

TEST(Td3, UpdateAllocatesNothingOnceWarm) {
  if (!kAllocCounting) GTEST_SKIP() << "allocation counting unavailable under ASan";
  Eigen::setNbThreads(1);
  Td3Config cfg;
  Td3 td3(cfg, tiny_nets(4, 2, 1), 4, 2, 3);
  Rng rng(4);
  const Batch b = random_batch(rng, 4, 2, 16);
  td3.update(b);
  td3.update(b);  // both branches (critic only, critic + actor) have run once
  const long before = test_alloc::g_count.load();
  for (int u = 0; u < 20; ++u) td3.update(b);
  EXPECT_EQ(test_alloc::g_count.load(), before);
}

TEST(Td3, IterationMacsCountsEveryProduct) {
  const NetworksConfig paper = cdds::rl::network_preset("paper", 25, 2);
  EXPECT_EQ(paper.actor.forward_macs(), 25 * 800 + 800 * 600 + 600 * 400 + 400 * 400 + 400 * 2);
  EXPECT_EQ(paper.critic.forward_macs(), 25 * 800 + 800 * 600 + 2 * 600 + 600 * 600 + 600);
  const int64_t a = paper.actor.forward_macs(), q = paper.critic.forward_macs();
  const int64_t critic_part = a + 4 * q + 2 * (2 * q - 25 * 800);
  const int64_t actor_part = a + q + (2 * 600 + 600 * 600 + 600) + (2 * a - 25 * 800);
  EXPECT_EQ(Td3::iteration_macs(paper, 2, 256), 256 * (2 * critic_part + actor_part) / 2);
}

TEST(Td3, UpdatingFromTheBufferIsSamplingThenUpdating) {
  // update(buffer) copies the sampled columns on the threads that read them first: the same
  // batches, so the same weights (every network and target, both products) as
  // ReplayBuffer::sample then update(batch), on one thread and on two; an odd batch makes the
  // halves uneven, and the actor's 77 parameters are stepped in halves cut at 32.
  auto run = [](int threads, bool from_buffer, cdds::nn::Products products) {
    Eigen::setNbThreads(threads);
    Td3Config cfg;
    cfg.batch_size = 33;
    NetworksConfig nets = tiny_nets(4, 2, 1);
    nets.actor.products = nets.critic.products = products;
    Td3 td3(cfg, nets, 4, 2, 17);
    ReplayBuffer buf(4, 2, 500, 9);
    Rng rng(3);
    for (int i = 0; i < 200; ++i) {
      const Eigen::VectorXf s = random_matrix(rng, 4, 1).cast<float>();
      const Eigen::VectorXf a = random_matrix(rng, 2, 1).cast<float>();
      const Eigen::VectorXf s2 = random_matrix(rng, 4, 1).cast<float>();
      buf.add(s, a, static_cast<float>(rng.uniform()), s2, i % 17 == 0, false);
    }
    Batch b;
    for (int u = 0; u < 7; ++u) {
      if (from_buffer) {
        td3.update(buf);
      } else {
        buf.sample(cfg.batch_size, b, threads);
        td3.update(b);
      }
    }
    std::vector<float> all;
    for (const cdds::nn::Mlp* net : {&td3.actor(), &td3.critic1(), &td3.critic2(),
                                     &td3.actor_target(), &td3.critic1_target(),
                                     &td3.critic2_target()})
      all.insert(all.end(), net->params().data(), net->params().data() + net->params().size());
    return all;
  };
  for (const auto products : {cdds::nn::Products::kEigen, cdds::nn::Products::kOrdered}) {
    const std::vector<float> reference = run(1, false, products);
    for (const int threads : {1, 2})
      for (const bool from_buffer : {false, true}) {
        const std::vector<float> got = run(threads, from_buffer, products);
        ASSERT_EQ(got.size(), reference.size());
        EXPECT_EQ(0, std::memcmp(got.data(), reference.data(), sizeof(float) * got.size()))
            << threads << " threads, from the buffer " << from_buffer;
      }
  }
  Eigen::setNbThreads(1);
}

TEST(Td3, TwoThreadsGiveTheSameWeightsAsOne) {
  // Every product in update() is single-threaded and each network stays on one thread, so the
  // twin-critic parallelism does not change a single bit; with gradient clipping on too (it
  // runs inside the actor step's parallel section), and with both ways of summing products.
  auto run = [](int threads, double max_grad_norm, cdds::nn::Products products) {
    Eigen::setNbThreads(threads);
    Td3Config cfg;
    cfg.max_grad_norm = max_grad_norm;
    NetworksConfig nets = tiny_nets(4, 2, 1);
    nets.actor.products = nets.critic.products = products;
    Td3 td3(cfg, nets, 4, 2, 17);
    Rng rng(5);
    const Batch b = random_batch(rng, 4, 2, 64);
    for (int u = 0; u < 6; ++u) td3.update(b);
    EXPECT_EQ(Eigen::nbThreads(), threads);  // restored after each update
    Eigen::VectorXf all(td3.actor().params().size() + td3.critic2().params().size());
    all << td3.actor().params(), td3.critic2().params();
    return all;
  };
  for (const auto products : {cdds::nn::Products::kEigen, cdds::nn::Products::kOrdered})
    for (const double clip : {0.0, 0.05}) {
      const Eigen::VectorXf one = run(1, clip, products), two = run(2, clip, products);
      Eigen::setNbThreads(1);
      EXPECT_EQ(std::memcmp(one.data(), two.data(), sizeof(float) * one.size()), 0) << clip;
    }
  // The clipping binds at 0.05: it changes the weights; the ordered sums are other sums.
  const auto eigen = cdds::nn::Products::kEigen;
  EXPECT_NE(run(1, 0.0, eigen), run(1, 0.05, eigen));
  EXPECT_NE(run(1, 0.0, eigen), run(1, 0.0, cdds::nn::Products::kOrdered));
  Eigen::setNbThreads(1);
}
