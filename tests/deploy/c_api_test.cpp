// The C API, driven from C (c_api_example.c). This test links cdds_policy alone: a deployment
// needs nothing else of cdds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "c_api_example.h"
#include "cdds/deploy/cdds_policy.h"
#include "cdds/deploy/policy.hpp"

namespace fs = std::filesystem;
using namespace cdds::deploy;

namespace {

// Deterministic weights in [-0.1, 0.1) without cdds::Rng (cdds_core is not linked here).
float next_weight(uint64_t& s) {
  s = s * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<float>((s >> 40) * (1.0 / 16777216.0) * 0.2 - 0.1);
}

class CApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() / ("cdds_c_api_test_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
    PolicyMeta meta;
    meta.v_max = 0.9;
    meta.omega_max = 1.1;
    meta.output_filter_alpha = 0.3;
    meta.output_filter_fade_range = 1.0;  // the scans below are 0.5 m away at the nearest:
    meta.arbitration_full_range = 0.3;    // filter and arbitration both act part-way
    meta.arbitration_free_range = 1.0;
    model_ = make_zero_actor({25, 64, 32, 2}, {"relu", "relu", "tanh"}, meta);
    uint64_t s = 12345;
    for (auto& w : model_.W) w = w.unaryExpr([&](float) { return next_weight(s); });
    for (auto& b : model_.b) b = b.unaryExpr([&](float) { return next_weight(s); });
    save_actor(path_, model_);
  }
  void TearDown() override { fs::remove(path_); }

  std::string path_;
  ActorModel model_;
};

TEST_F(CApiTest, CClientGetsWhatPolicyComputes) {
  std::vector<float> scan(360);
  for (int i = 0; i < 360; ++i) scan[size_t(i)] = 0.5f + 0.02f * static_cast<float>(i % 97);
  const std::vector<float> speeds = {0.5f, 0.2f, 0.4f, 0.1f, 0.9f, -0.5f, 0.6f, 0.0f,
                                     0.0f, 0.0f,  0.0f, 0.0f};
  std::vector<float> v(3), w(3);
  char err[256] = "untouched";
  ASSERT_EQ(cdds_example_drive(path_.c_str(), scan.data(), 360, speeds.data(), 3, v.data(),
                               w.data(), err, sizeof err),
            0)
      << err;
  EXPECT_STREQ(err, "");
  Policy policy(model_);
  for (int k = 0; k < 3; ++k) {
    const float* s = &speeds[size_t(4 * k)];
    const Command c = policy.act_scan(scan.data(), 360, s[0], s[1], s[2], s[3]);
    EXPECT_FLOAT_EQ(v[size_t(k)], static_cast<float>(c.v_ref)) << "step " << k;
    EXPECT_FLOAT_EQ(w[size_t(k)], static_cast<float>(c.omega_ref)) << "step " << k;
  }
}

TEST_F(CApiTest, LoadFailureGivesNullAndAMessage) {
  char err[256];
  EXPECT_EQ(cdds_policy_load("/nonexistent/actor.h5", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("/nonexistent/actor.h5: not a readable HDF5 file"),
            std::string::npos)
      << err;
  char tiny[6];
  EXPECT_EQ(cdds_policy_load("/nonexistent/actor.h5", tiny, sizeof tiny), nullptr);
  EXPECT_EQ(std::strlen(tiny), 5u);  // truncated, still terminated
  EXPECT_EQ(cdds_policy_load("/nonexistent/actor.h5", nullptr, 0), nullptr);
  EXPECT_EQ(cdds_policy_load(nullptr, err, sizeof err), nullptr);
  const std::vector<float> speeds(4, 0.f);
  std::vector<float> scan(360, 1.f), v(1), w(1);
  EXPECT_EQ(cdds_example_drive("/nonexistent/actor.h5", scan.data(), 360, speeds.data(), 1,
                               v.data(), w.data(), err, sizeof err),
            -1);
}

TEST_F(CApiTest, MisuseIsReportedNotFatal) {
  EXPECT_EQ(cdds_example_misuse(path_.c_str()), 5);
}

TEST_F(CApiTest, AGuardedFileTakesRawScansOnlyAndGuardsAsPolicyDoes) {
  model_.meta.guard = {0.1, 0.03, 2.0};
  save_actor(path_, model_);
  char err[128];
  cdds_policy* p = cdds_policy_load(path_.c_str(), err, sizeof err);
  ASSERT_NE(p, nullptr) << err;
  Policy policy(model_);
  // A wall 12 cm ahead of the LiDAR (on the footprint's front edge); the chair at 0.8 m/s.
  std::vector<float> scan(360);
  for (int i = 0; i < 360; ++i) {
    const double a = -3.14159265358979 / 2 + (i + 0.5) * 3.14159265358979 / 360;
    scan[size_t(i)] = std::cos(a) > 0.05 ? static_cast<float>(0.12 / std::cos(a)) : 6.f;
  }
  float v = -1, w = -1;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(cdds_policy_act(p, scan.data(), 360, 0.8f, 0.3f, 0.8f, 0.0f, &v, &w), 0);
    const Command c = policy.act_scan(scan.data(), 360, 0.8f, 0.3f, 0.8f, 0.0f);
    EXPECT_FLOAT_EQ(v, static_cast<float>(c.v_ref)) << "step " << k;
    EXPECT_FLOAT_EQ(w, static_cast<float>(c.omega_ref)) << "step " << k;
  }
  EXPECT_TRUE(policy.guarded());
  std::vector<float> bins(21, 1.f);
  EXPECT_EQ(cdds_policy_act(p, bins.data(), 21, 0.5f, 0.f, 0.f, 0.f, &v, &w), -1);
  cdds_policy_free(p);
}

TEST_F(CApiTest, AccessorsReportTheMetadata) {
  char err[128];
  cdds_policy* p = cdds_policy_load(path_.c_str(), err, sizeof err);
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(cdds_policy_lidar_bins(p), 21);
  EXPECT_EQ(cdds_policy_lidar_beams(p), 360);
  EXPECT_FLOAT_EQ(cdds_policy_v_max(p), 0.9f);
  EXPECT_FLOAT_EQ(cdds_policy_omega_max(p), 1.1f);
  cdds_policy_free(p);
}

}  // namespace
