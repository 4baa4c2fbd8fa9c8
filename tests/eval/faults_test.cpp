// The fault file (cdds/eval/faults.hpp) and the user's faults of the simulated driver.
#include "cdds/eval/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "cdds/core/error.hpp"

using namespace cdds::eval;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    load_faults(path, sets);
  } catch (const cdds::InputError& e) {
    return e.what();
  }
  return "no error";
}

DriverConfig steady() {
  DriverConfig c;
  c.reaction_delay = 0;
  c.tremor_v = 0;
  c.tremor_omega = 0;
  c.drift_omega = 0;
  c.corner_cut = 0;
  return c;
}

}  // namespace

TEST(FaultFile, ReadsEverySectionAndOverrides) {
  const std::string path = write_file(
      "faults_good.yaml",
      "faults:\n  lidar: {dropout: 0.3}\n  odometry: {scale_v: -0.05}\n  user: {tremor_hz: 4, "
      "tremor_amplitude_omega: 0.4}\n");
  const EvalFaults f = load_faults(path, {"faults.lidar.latency=1"});
  EXPECT_EQ(f.sensors.lidar.dropout, 0.3);
  EXPECT_EQ(f.sensors.lidar.latency, 1);
  EXPECT_EQ(f.sensors.odometry.scale_v, -0.05);
  EXPECT_EQ(f.user.tremor_hz, 4);
  EXPECT_TRUE(f.any());
  EXPECT_NE(f.yaml.find("latency: 1"), std::string::npos);
  EXPECT_EQ(describe_faults(f),
            "lidar.dropout=0.3 lidar.latency=1 odometry.scale_v=-0.05 user.tremor_hz=4 "
            "user.tremor_amplitude_omega=0.4");
  const EvalFaults none = load_faults("", {});
  EXPECT_FALSE(none.any());
  EXPECT_EQ(describe_faults(none), "none");
  EXPECT_TRUE(none.yaml.empty());
  const EvalFaults late = load_faults("", {"faults.lidar.latency=1", "faults.lidar.stamp=arrival"});
  EXPECT_TRUE(late.sensors.lidar.stamp_on_arrival);
  EXPECT_EQ(describe_faults(late), "lidar.latency=1 lidar.stamp=arrival");
}

TEST(FaultFile, BadKeysNameFileLineAndKey) {
  const std::string path =
      write_file("faults_bad.yaml", "faults:\n  user:\n    tremor_hz: 4\n    let_go: 0.1\n");
  EXPECT_NE(error_of(path).find("faults_bad.yaml:4: faults.user.let_go: unknown key"),
            std::string::npos)
      << error_of(path);
  const std::string top = write_file("faults_top.yaml", "faults: {}\nlidar: {dropout: 0.3}\n");
  EXPECT_NE(error_of(top).find("faults_top.yaml:2: lidar: unknown key"), std::string::npos)
      << error_of(top);
  EXPECT_NE(error_of("", {"faults.odometry.slip=2"}).find("--set faults.odometry.slip"),
            std::string::npos);
  EXPECT_NE(error_of(::testing::TempDir() + "no_such_faults.yaml").find("no_such_faults.yaml"),
            std::string::npos);
}

TEST(UserFaults, TremorAddsASinusoidAndALetGoCentresTheJoystick) {
  DriverConfig plain = steady();
  DriverConfig shaky = steady();
  shaky.faults.tremor_hz = 4;
  shaky.faults.tremor_amplitude_omega = 0.3;
  Driver a(plain, {{0, 0}, {100, 0}});
  Driver b(shaky, {{0, 0}, {100, 0}});
  a.reset(3);
  b.reset(3);
  double low = 0, high = 0;
  for (int k = 0; k < 50; ++k) {
    const double d = b.command({0, 0, 0}, 0.1).omega - a.command({0, 0, 0}, 0.1).omega;
    low = std::min(low, d);
    high = std::max(high, d);
  }
  // Sampled at 10 Hz a 4 Hz wave still reaches most of its amplitude either way.
  EXPECT_GT(high, 0.2);
  EXPECT_LT(low, -0.2);
  EXPECT_LE(high, 0.3 + 1e-9);

  DriverConfig hand = steady();
  hand.faults.let_go_rate = 1.0;  // about once a second, for a second
  Driver c(hand, {{0, 0}, {100, 0}});
  c.reset(4);
  int centred = 0;
  for (int k = 0; k < 200; ++k) {
    const UserCommand u = c.command({0, 0, 0}, 0.1);
    centred += u.v == 0 && u.omega == 0 ? 1 : 0;
  }
  EXPECT_GT(centred, 40);
  EXPECT_LT(centred, 180);
}
