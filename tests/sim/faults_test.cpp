// The sensor faults (cdds/sim/faults.hpp): each changes the measured scan or speeds as
// documented, and none changes anything when off.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "cdds/core/error.hpp"
#include "cdds/sim/faults.hpp"
#include "cdds/sim/simulation.hpp"

using namespace cdds::sim;

namespace {

// A room whose walls every beam hits within range (the chair in the middle, facing +x).
const char* kRoom = R"(name: room
arena: {width: 6, height: 6}
start: {pose: [3, 3, 0]}
)";

// A long wall 0.4 m ahead of the LiDAR (its face at x = 3.95), nothing else within range.
const char* kWall = R"(name: wall
arena: {width: 30, height: 30}
walls:
  - {from: [4, 0], to: [4, 30]}
start: {pose: [3, 15, 0]}
)";

// The same with a glass box 0.3 m ahead of the LiDAR, across the beams straight ahead.
const char* kGlass = R"(name: glass
arena: {width: 30, height: 30}
walls:
  - {from: [4, 0], to: [4, 30]}
boxes:
  - {center: [3.75, 15], size: [0.1, 0.4], surface: glass}
start: {pose: [3, 15, 0]}
)";

std::shared_ptr<const WorldSpec> world(const char* text) {
  return std::make_shared<const WorldSpec>(parse_world(text, "test.yaml"));
}

std::shared_ptr<const LidarSpec> lidar(double sigma = 0) {
  LidarSpec l;
  l.noise_sigma = sigma;
  return std::make_shared<const LidarSpec>(l);
}

std::shared_ptr<const FaultSpec> faults(const LidarFaults& l, const OdometryFaults& o = {}) {
  FaultSpec f;
  f.lidar = l;
  f.odometry = o;
  return std::make_shared<const FaultSpec>(f);
}

int count(const std::vector<float>& scan, float value) {
  int n = 0;
  for (float r : scan) n += r == value ? 1 : 0;
  return n;
}

}  // namespace

TEST(Faults, OffChangesNothing) {
  auto chair = std::make_shared<const ChairSpec>();
  Simulation plain(world(kRoom), chair, lidar(0.01));
  Simulation off(world(kRoom), chair, lidar(0.01), std::make_shared<const FaultSpec>());
  plain.reset(7);
  off.reset(7);
  for (int k = 0; k < 30; ++k) {
    ASSERT_EQ(plain.scan(), off.scan());
    ASSERT_EQ(off.measured_scan(), off.scan());
    ASSERT_EQ(off.measured_v(), off.v());
    ASSERT_EQ(off.measured_omega(), off.omega());
    plain.step(0.3, 0.2);
    off.step(0.3, 0.2);
  }
  EXPECT_EQ(plain.pose().x, off.pose().x);
}

TEST(Faults, DropoutReadsRangeMaxOnTheDocumentedShareOfBeams) {
  LidarFaults l;
  l.dropout = 0.3;
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  sim.reset(1);
  const float rmax = static_cast<float>(sim.lidar().range_max);
  ASSERT_EQ(count(sim.scan(), rmax), 0);  // every beam hits a wall
  int dropped = 0, beams = 0;
  for (int k = 0; k < 50; ++k) {
    sim.step(0, 0);
    EXPECT_EQ(count(sim.scan(), rmax), 0);  // the true scan keeps its returns
    dropped += count(sim.measured_scan(), rmax);
    beams += static_cast<int>(sim.scan().size());
    for (size_t i = 0; i < sim.scan().size(); ++i)
      if (sim.measured_scan()[i] != rmax) ASSERT_EQ(sim.measured_scan()[i], sim.scan()[i]);
  }
  EXPECT_NEAR(static_cast<double>(dropped) / beams, 0.3, 0.01);
}

TEST(Faults, BurstsBlindRunsOfAdjacentBeams) {
  LidarFaults l;
  l.burst_share = 0.1;
  l.burst_beams = 20;
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  sim.reset(2);
  const float rmax = static_cast<float>(sim.lidar().range_max);
  int blind = 0, beams = 0;
  for (int k = 0; k < 200; ++k) {
    sim.step(0, 0);
    const std::vector<float>& m = sim.measured_scan();
    const int n = static_cast<int>(m.size());
    for (int i = 0; i < n;) {
      if (m[i] != rmax) {
        ++i;
        continue;
      }
      int j = i;
      while (j < n && m[j] == rmax) ++j;
      if (j < n) EXPECT_GE(j - i, 20) << "a blind run cut short inside the scan";
      blind += j - i;
      i = j;
    }
    beams += n;
  }
  // A beam is blind if a burst started at it or at one of the 19 before: 1 - (1 - 0.1/20)^20.
  EXPECT_NEAR(static_cast<double>(blind) / beams, 1 - std::pow(1 - 0.005, 20), 0.015);
}

TEST(Faults, NoReturnBeyondTheIncidenceCutoff) {
  LidarFaults l;
  l.incidence_max = 70 * M_PI / 180;
  auto chair = std::make_shared<const ChairSpec>();
  Simulation clear(world(kWall), chair, lidar());
  Simulation sim(world(kWall), chair, lidar(), faults(l));
  clear.reset(3);
  sim.reset(3);
  const float rmax = static_cast<float>(sim.lidar().range_max);
  int cut = 0;
  for (int i = 0; i < sim.lidar().beams; ++i) {
    const double incidence = std::abs(sim.beam_angle(i));  // the wall faces the LiDAR
    if (clear.scan()[i] == rmax) continue;  // beyond the range anyway
    if (incidence < 69.5 * M_PI / 180) {
      EXPECT_EQ(sim.scan()[i], clear.scan()[i]) << "beam " << i;
    } else if (incidence > 70.5 * M_PI / 180) {
      EXPECT_EQ(sim.scan()[i], rmax) << "beam " << i;
      ++cut;
    }
  }
  EXPECT_GT(cut, 20);
}

TEST(Faults, GlassReturnsNothingButStopsTheChair) {
  auto chair = std::make_shared<const ChairSpec>();
  Simulation wall(world(kWall), chair, lidar());
  Simulation glass(world(kGlass), chair, lidar());
  wall.reset(4);
  glass.reset(4);
  EXPECT_EQ(glass.scan(), wall.scan());  // the beams go through to the wall behind
  bool hit = false;
  for (int k = 0; k < 20 && !hit; ++k) {
    glass.step(0.5, 0);
    hit = glass.collided();
  }
  EXPECT_TRUE(hit);

  // glass_boxes = 1: the same box, opaque in the world file, is glass in every run.
  std::string text = kGlass;
  text.replace(text.find(", surface: glass"), 16, "");
  auto opaque = std::make_shared<const WorldSpec>(parse_world(text, "opaque.yaml"));
  Simulation seen(opaque, chair, lidar());
  seen.reset(4);
  EXPECT_NE(seen.scan(), wall.scan());
  LidarFaults l;
  l.glass_boxes = 1;
  Simulation drawn(opaque, chair, lidar(), faults(l));
  drawn.reset(4);
  EXPECT_EQ(drawn.scan(), wall.scan());
}

TEST(Faults, GlassReturnsNearNormalIncidenceWithGlassReturn) {
  // glass_return = 20 degrees: the glass face 0.15 m ahead of the LiDAR (x = 3.70, y in
  // [14.8, 15.2]) returns the beams that meet it within 20 degrees of its normal; the beams at
  // 30-50 degrees still go through it to the wall behind (0.4 m ahead), as the opaque box's
  // would not.
  auto chair = std::make_shared<const ChairSpec>();
  LidarFaults l;
  l.glass_return = 20 * M_PI / 180;
  Simulation glass(world(kGlass), chair, lidar(), faults(l));
  Simulation wall(world(kWall), chair, lidar());
  glass.reset(4);
  wall.reset(4);
  int near = 0, through = 0;
  for (int i = 0; i < glass.lidar().beams; ++i) {
    const double a = std::abs(glass.beam_angle(i));
    const float r = glass.scan()[static_cast<size_t>(i)];
    if (a < 18 * M_PI / 180) {
      EXPECT_NEAR(r, 0.15 / std::cos(a), 2e-3) << i;
      ++near;
    } else if (a > 30 * M_PI / 180 && a < 50 * M_PI / 180) {
      EXPECT_EQ(r, wall.scan()[static_cast<size_t>(i)]) << i;
      ++through;
    }
  }
  EXPECT_GT(near, 50);
  EXPECT_GT(through, 30);
}

TEST(Faults, DustReadsRangeMin) {
  LidarFaults l;
  l.spurious = 0.05;
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  sim.reset(5);
  const float rmin = static_cast<float>(sim.lidar().range_min);
  int dust = 0, beams = 0;
  for (int k = 0; k < 50; ++k) {
    sim.step(0, 0);
    dust += count(sim.measured_scan(), rmin);
    beams += static_cast<int>(sim.scan().size());
  }
  EXPECT_NEAR(static_cast<double>(dust) / beams, 0.05, 0.006);
}

TEST(Faults, LatencyGivesTheScanOfPeriodsBefore) {
  LidarFaults l;
  l.latency = 2;
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  sim.reset(6);
  std::vector<std::vector<float>> truth{sim.scan()};
  EXPECT_EQ(sim.measured_scan(), truth[0]);
  for (int k = 1; k < 20; ++k) {
    sim.step(0.5, 0.3);
    truth.push_back(sim.scan());
    EXPECT_EQ(sim.measured_scan(), truth[static_cast<size_t>(std::max(0, k - 2))]) << k;
    // Its stamp says how old it is (the run's first scan until there is an older one).
    EXPECT_DOUBLE_EQ(sim.measured_scan_stamp_age(), std::min(k, 2) * sim.chair().control_period);
  }
  EXPECT_NE(truth[19], truth[17]);  // the chair moved: the test could fail
  sim.reset(6);
  EXPECT_EQ(sim.measured_scan_stamp_age(), 0.0);

  l.stamp_on_arrival = true;  // a driver that stamps on receipt: every scan looks new
  Simulation late(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  late.reset(6);
  for (int k = 1; k < 5; ++k) late.step(0.5, 0.3);
  EXPECT_EQ(late.measured_scan_stamp_age(), 0.0);
}

TEST(Faults, ALostScanRepeatsThePreviousOne) {
  LidarFaults l;
  l.scan_drop = 1;  // every scan after the first is lost
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  sim.reset(7);
  const std::vector<float> first = sim.scan();
  for (int k = 0; k < 10; ++k) sim.step(0.5, 0.3);
  EXPECT_NE(sim.scan(), first);
  EXPECT_EQ(sim.measured_scan(), first);
  EXPECT_DOUBLE_EQ(sim.measured_scan_stamp_age(), 10 * sim.chair().control_period);  // its stamp

  l.scan_drop = 0.5;
  Simulation half(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults(l));
  half.reset(7);
  int fresh = 0;
  for (int k = 0; k < 200; ++k) {
    half.step(0.3, 0.4);
    fresh += half.measured_scan() == half.scan() ? 1 : 0;
  }
  EXPECT_NEAR(fresh / 200.0, 0.5, 0.1);
}

TEST(Faults, OdometryScaleBiasAndSlip) {
  OdometryFaults o;
  o.scale_v = 0.05;
  o.scale_omega = -0.05;
  o.bias_omega = 0.01;
  Simulation sim(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults({}, o));
  sim.reset(8);
  EXPECT_DOUBLE_EQ(sim.measured_omega(), 0.01);  // the bias at rest
  for (int k = 0; k < 10; ++k) sim.step(0.4, 0.3);
  ASSERT_GT(sim.v(), 0.2);
  EXPECT_NEAR(sim.measured_v(), 1.05 * sim.v(), 1e-12);
  EXPECT_NEAR(sim.measured_omega(), 0.95 * sim.omega() + 0.01, 1e-12);
  EXPECT_EQ(sim.measured_scan(), sim.scan());  // no LiDAR fault

  OdometryFaults s;
  s.slip = 1;
  s.slip_error = 0.5;
  Simulation slipping(world(kRoom), std::make_shared<const ChairSpec>(), lidar(), faults({}, s));
  slipping.reset(8);
  for (int k = 0; k < 10; ++k) slipping.step(0.4, 0.3);
  EXPECT_NEAR(slipping.measured_v(), 1.5 * slipping.v(), 1e-12);
  EXPECT_NEAR(slipping.measured_omega(), 1.5 * slipping.omega(), 1e-12);
}

TEST(Faults, ParsedStrictlyWithFileLineAndKey) {
  auto parse = [](const std::string& text) {
    cdds::io::YamlDoc doc = cdds::io::YamlDoc::from_string(text, "f.yaml");
    cdds::io::MapReader r(doc, doc.root(), "");
    FaultSpec f = parse_faults(r);
    r.finish();
    return f;
  };
  const FaultSpec f = parse("lidar: {dropout: 0.3, latency: 1}\nodometry: {scale_v: -0.05}\n");
  EXPECT_EQ(f.lidar.dropout, 0.3);
  EXPECT_EQ(f.lidar.latency, 1);
  EXPECT_EQ(f.odometry.scale_v, -0.05);
  EXPECT_TRUE(f.any());
  EXPECT_FALSE(parse("{}").any());
  auto message = [&](const std::string& text) {
    try {
      parse(text);
    } catch (const cdds::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("lidar:\n  dropuot: 0.3\n").find("f.yaml:2: lidar.dropuot: unknown key"),
            std::string::npos)
      << message("lidar:\n  dropuot: 0.3\n");
  EXPECT_NE(message("lidar: {dropout: 1.5}\n").find("lidar.dropout"), std::string::npos);
  EXPECT_NE(message("odometry: {scale: 0.05}\n").find("odometry.scale"), std::string::npos);
  EXPECT_NE(message("lidar: {latency: fast}\n").find("lidar.latency"), std::string::npos);
  EXPECT_TRUE(parse("lidar: {stamp: arrival}\n").lidar.stamp_on_arrival);
  EXPECT_FALSE(parse("lidar: {stamp: capture}\n").lidar.stamp_on_arrival);
  EXPECT_NE(message("lidar: {stamp: late}\n").find("f.yaml:1: lidar.stamp"), std::string::npos)
      << message("lidar: {stamp: late}\n");
}
