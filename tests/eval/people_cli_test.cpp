// End-to-end: the people suite (worlds/people) with the three controllers, a few runs each. Every
// scenario has its people rows and columns, the per-run pictures show the people, the output is
// the same on 1 and 2 threads, and a suite without people writes no people columns.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"

namespace fs = std::filesystem;
using cdds::test::run_cdds;
using cdds::test::slurp;

namespace {

const std::string kSource = CDDS_SOURCE_DIR;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = cdds::test::fresh_dir("people_cli_" + name);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(PeopleSuite, EveryControllerRunsAmongPeopleOnOneAndTwoThreadsAlike) {
  const fs::path tmp = fresh_dir("suite");
  const std::string common = "eval --controllers cdds,vfh,brs --policy " + kSource +
                             "/policies/cdds_default.h5 --suite " + kSource +
                             "/worlds/people --runs 2 --out ";
  const auto one = run_cdds(common + (tmp / "one").string() + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto two = run_cdds(common + (tmp / "two").string() + " --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string csv = slurp(tmp / "one" / "results.csv");
  EXPECT_EQ(csv, slurp(tmp / "two" / "results.csv"));
  EXPECT_EQ(slurp(tmp / "one" / "table.md"), slurp(tmp / "two" / "table.md"));

  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> cols = split(header);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  };
  const int scenario = col("scenario"), chair = col("chair_caused"), person = col("person_caused"),
            closest = col("min_person_distance"), personal = col("personal_share"),
            lost = col("walking_lost"), outcome = col("outcome");
  int rows = 0, near_someone = 0;
  std::vector<std::string> scenarios;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> c = split(line);
    ASSERT_EQ(c.size(), cols.size()) << line;
    ++rows;
    if (scenarios.empty() || scenarios.back() != c[scenario]) scenarios.push_back(c[scenario]);
    EXPECT_TRUE(c[chair] == "0" || c[chair] == "1") << line;
    EXPECT_GE(std::stoi(c[person]), 0);
    if (c[chair] == "1") {
      EXPECT_EQ(c[outcome], "collision") << line;
    }
    const double share = std::stod(c[personal]);
    EXPECT_GE(share, 0.0);
    EXPECT_LE(share, 1.0);
    EXPECT_GE(std::stod(c[lost]), 0.0);
    if (std::stod(c[closest]) < 1.2) ++near_someone;
  }
  EXPECT_EQ(rows, 12 * 3 * 2);  // 12 worlds x 3 controllers x 2 runs
  EXPECT_EQ(scenarios.size(), 12u);
  EXPECT_GT(near_someone, rows / 2) << "the people do meet the chair";

  const std::string table = slurp(tmp / "one" / "table.md");
  size_t count = 0;
  for (size_t p = 0; (p = table.find("Chair-caused collisions with people", p)) != std::string::npos; ++p)
    ++count;
  EXPECT_EQ(count, 12u);
  for (const char* row : {"Person-caused contacts", "Least distance to a person",
                          "Time with a person within 0.45 m / 1.2 m", "Time frozen while the user pushes",
                          "People's walking lost"})
    EXPECT_NE(table.find(row), std::string::npos) << row;

  // Run 0 of each scenario, per controller, pictured with its people and linked from the report.
  const std::string report = slurp(tmp / "one" / "report.html");
  for (const char* c : {"cdds", "vfh", "brs"}) {
    const fs::path svg = tmp / "one" / "trajectories" / (std::string("lobby_ignore.run0.") + c + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string text = slurp(svg);
    EXPECT_NE(text.find("#7b3294"), std::string::npos) << "people's paths drawn";
    EXPECT_NE(report.find(std::string("lobby_ignore.run0.") + c + ".svg"), std::string::npos);
  }
}

TEST(PeopleSuite, ASuiteWithoutPeopleHasNoPeopleColumnsOrRows) {
  const fs::path tmp = fresh_dir("none");
  const auto r = run_cdds("eval --controllers vfh,brs --world " + kSource +
                          "/worlds/eval/corridor.yaml --runs 1 --out " + (tmp / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(slurp(tmp / "out" / "results.csv").find("chair_caused"), std::string::npos);
  EXPECT_EQ(slurp(tmp / "out" / "table.md").find("people"), std::string::npos);
}
