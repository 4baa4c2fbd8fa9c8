#include "cdds/rl/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "alloc_counter.hpp"

using cdds::rl::Batch;
using cdds::rl::ReplayBuffer;

namespace {
Eigen::VectorXf filled(int n, float v) { return Eigen::VectorXf::Constant(n, v); }
}  // namespace

TEST(ReplayBuffer, RingWrapsAndOverwritesTheOldest) {
  ReplayBuffer buf(2, 1, 5, 1);
  for (int t = 0; t < 7; ++t) {
    const int64_t idx = buf.add(filled(2, float(t)), filled(1, 0.5f), float(t), filled(2, t + 1.f),
                                false, false);
    EXPECT_EQ(idx, t % 5);
  }
  EXPECT_EQ(buf.size(), 5);
  EXPECT_EQ(buf.reward(0), 5.f);  // t = 5 overwrote slot 0
  EXPECT_EQ(buf.reward(1), 6.f);
  EXPECT_EQ(buf.reward(2), 2.f);  // still the original
  EXPECT_EQ(buf.obs(1)[0], 6.f);
}

TEST(ReplayBuffer, TerminatedAndTruncatedGiveDifferentNotDone) {
  ReplayBuffer buf(1, 1, 10, 1);
  const int64_t a = buf.add(filled(1, 0), filled(1, 0), 0, filled(1, 0), true, false);
  const int64_t b = buf.add(filled(1, 0), filled(1, 0), 0, filled(1, 0), false, true);
  const int64_t c = buf.add(filled(1, 0), filled(1, 0), 0, filled(1, 0), false, false);
  EXPECT_EQ(buf.not_done(a), 0.f);
  EXPECT_EQ(buf.not_done(b), 1.f);  // a time limit is not terminal
  EXPECT_EQ(buf.not_done(c), 1.f);
}

TEST(ReplayBuffer, MemoryIsStructureOfArraysFloats) {
  const int obs = 25, act = 2;
  ReplayBuffer buf(obs, act, 1000, 1);
  EXPECT_EQ(buf.storage_bytes(), int64_t(1000) * (2 * obs + act + 2) * 4);
  EXPECT_EQ(ReplayBuffer::kDefaultCapacity, 1000000);
}

TEST(ReplayBuffer, AddingAndSamplingAllocateNothing) {
  if (!kAllocCounting) GTEST_SKIP() << "allocation counting unavailable under ASan";
  ReplayBuffer buf(4, 2, 100, 1);
  const Eigen::VectorXf o = filled(4, 1), a = filled(2, 0.5f);
  Batch batch;
  buf.add(o, a, 1, o, false, false);
  buf.sample(32, batch);  // sizes the batch once
  const long before = test_alloc::g_count.load();
  for (int t = 0; t < 500; ++t) buf.add(o, a, float(t), o, t % 7 == 0, false);
  for (int t = 0; t < 50; ++t) buf.sample(32, batch);
  EXPECT_EQ(test_alloc::g_count.load(), before);
}

TEST(ReplayBuffer, TwoThreadsSampleTheSameBatchAsOne) {
  // The trainer samples with two threads; the indices are drawn in order either way.
  auto fill = [](ReplayBuffer& buf) {
    for (int t = 0; t < 300; ++t)
      buf.add(filled(5, float(t)), filled(2, -float(t)), 0.5f * t, filled(5, t + 0.25f),
              t % 11 == 0, false);
  };
  ReplayBuffer one(5, 2, 256, 3), two(5, 2, 256, 3);
  fill(one);
  fill(two);
  Batch a, b;
  for (int k = 0; k < 20; ++k) {
    one.sample(129, a, 1);
    two.sample(129, b, 2);
    ASSERT_EQ(a.obs, b.obs);
    ASSERT_EQ(a.act, b.act);
    ASSERT_EQ(a.reward, b.reward);
    ASSERT_EQ(a.next_obs, b.next_obs);
    ASSERT_EQ(a.not_done, b.not_done);
  }
  EXPECT_NE(a.obs.col(0), a.obs.col(1));  // a batch of distinct draws, not one column copied
}

TEST(ReplayBuffer, SamplingIsUniformAndCopiesWholeTransitions) {
  const int cap = 20;
  ReplayBuffer buf(3, 1, cap, 7);
  for (int t = 0; t < cap; ++t)
    buf.add(filled(3, float(t)), filled(1, -float(t)), 10.f * t, filled(3, t + 0.5f), false, false);
  Batch b;
  std::vector<int> count(cap, 0);
  const int draws = 200000;
  for (int k = 0; k < draws / 100; ++k) {
    buf.sample(100, b);
    for (int j = 0; j < 100; ++j) {
      const int t = static_cast<int>(b.obs(0, j));
      ASSERT_EQ(b.act(0, j), -float(t));
      ASSERT_EQ(b.reward[j], 10.f * t);
      ASSERT_EQ(b.next_obs(2, j), t + 0.5f);
      ++count[t];
    }
  }
  // Chi-square with 19 degrees of freedom: the 99.9% quantile is 43.8.
  const double expected = double(draws) / cap;
  double chi2 = 0;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 43.8);
}

TEST(ReplayBuffer, SameSeedSamplesTheSameIndices) {
  ReplayBuffer a(1, 1, 50, 3), b(1, 1, 50, 3);
  for (int t = 0; t < 50; ++t) {
    a.add(filled(1, t), filled(1, 0), 0, filled(1, 0), false, false);
    b.add(filled(1, t), filled(1, 0), 0, filled(1, 0), false, false);
  }
  Batch ba, bb;
  a.sample(64, ba);
  b.sample(64, bb);
  EXPECT_EQ(ba.obs, bb.obs);
}

TEST(ReplayBuffer, AddRewardChangesOneTransition) {
  ReplayBuffer buf(1, 1, 4, 1);
  for (int t = 0; t < 3; ++t) buf.add(filled(1, 0), filled(1, 0), 1.f, filled(1, 0), false, false);
  buf.add_reward(1, -2.5f);
  EXPECT_EQ(buf.reward(0), 1.f);
  EXPECT_EQ(buf.reward(1), -1.5f);
  EXPECT_EQ(buf.reward(2), 1.f);
}
