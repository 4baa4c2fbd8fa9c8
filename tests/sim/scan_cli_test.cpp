// `cdds scan` end to end.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

// Runs a shell command; returns its exit code and captures stdout (stderr merged).
int run(const std::string& cmd, std::string* out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  out->clear();
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  return WEXITSTATUS(pclose(p));
}

}  // namespace

TEST(ScanCli, PrintsBeamsAndBins) {
  std::string out;
  const std::string cmd = std::string(CDDS_BINARY) + " scan --world " + CDDS_SOURCE_DIR +
                          "/worlds/maze_10x10.yaml --pose 1 1 0";
  ASSERT_EQ(run(cmd, &out), 0) << out;
  std::istringstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "kind,index,angle_rad,range_m,normalised");
  int beams = 0, bins = 0;
  double bin0 = -1;
  while (std::getline(in, line)) {
    if (line.rfind("beam,", 0) == 0) ++beams;
    if (line.rfind("bin,", 0) == 0) {
      if (bins == 0) {
        double ang = 0, range = 0, norm = 0;
        ASSERT_EQ(std::sscanf(line.c_str(), "bin,0,%lf,%lf,%lf", &ang, &range, &norm), 3);
        bin0 = range;
      }
      ++bins;
    }
  }
  EXPECT_EQ(beams, 360);
  EXPECT_EQ(bins, 21);
  // Facing +x at (1, 1): the rightmost sector sees the bottom wall (y = 0) 1 m away.
  EXPECT_NEAR(bin0, 1.0, 2e-3);
}

TEST(ScanCli, BadWorldExitsWithCode2) {
  std::string out;
  const std::string cmd = std::string(CDDS_BINARY) + " scan --world " + CDDS_SOURCE_DIR +
                          "/worlds/maze_10x10.yaml --pose 1 1 0 --set arena.width=-1";
  EXPECT_EQ(run(cmd, &out), 2);
  EXPECT_NE(out.find("--set arena.width: must be in (0, 1000] m, got -1"), std::string::npos) << out;
}

TEST(ScanCli, PeopleWalkForTheGivenTimeAndAreListedAndSeen) {
  // A person stands 3 m ahead of the chair's sensor in an empty hall; after 2 s the one who
  // starts walking at t = 1 s has moved.
  const std::string world = std::string(CDDS_SOURCE_DIR) + "/worlds/people/hall_crossing_yield.yaml";
  std::string at0, at6;
  ASSERT_EQ(run(std::string(CDDS_BINARY) + " scan --world " + world + " --pose 4.0 3.0 1.5708",
                &at0), 0) << at0;
  ASSERT_EQ(run(std::string(CDDS_BINARY) + " scan --world " + world +
                    " --pose 4.0 3.0 1.5708 --time 6", &at6), 0) << at6;
  auto people = [](const std::string& out) {
    std::vector<std::array<double, 3>> rows;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      int id = 0;
      double x = 0, y = 0, d = 0;
      if (std::sscanf(line.c_str(), "person,%d,%lf,%lf,%lf", &id, &x, &y, &d) == 4)
        rows.push_back({x, y, d});
    }
    return rows;
  };
  auto mid_beam = [](const std::string& out) {
    std::istringstream in(out);
    double best = 1e9;
    for (std::string line; std::getline(in, line);) {
      int i = 0;
      double a = 0, r = 0, n = 0;
      if (std::sscanf(line.c_str(), "beam,%d,%lf,%lf,%lf", &i, &a, &r, &n) == 4 && std::abs(a) < 0.02)
        best = std::min(best, r);
    }
    return best;
  };
  const auto p0 = people(at0), p6 = people(at6);
  ASSERT_EQ(p0.size(), 3u);
  ASSERT_EQ(p6.size(), 3u);
  // The first person (route from (4, 1) up x = 4) stands at (4, 1) at t = 0, behind the chair:
  // unseen; by t = 6 s they have walked up to the chair, which faces +y, and stand ahead of it.
  EXPECT_NEAR(p0[0][0], 4.0, 0.45);
  EXPECT_NEAR(p0[0][1], 1.0, 0.45);
  EXPECT_GT(p6[0][1], p0[0][1] + 1.0);
  EXPECT_GT(mid_beam(at0), 5.0);  // nothing ahead at t = 0 (the hall is 10 m tall)
  EXPECT_EQ(run(std::string(CDDS_BINARY) + " scan --world " + world + " --pose 4 3 0 --time -1",
                &at0), 2) << at0;
}
