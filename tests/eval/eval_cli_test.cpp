// End-to-end tests of `cdds eval` (the binary): a smoke evaluation writes every output file; the
// driver that drives into a wall makes BRS collide and not VFH+; bad input exits with code 2 and
// a one-line message.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cdds/deploy/actor_model.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSource = CDDS_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string err;
};

Result run_cdds(const std::string& args, const fs::path& tmp) {
  const fs::path err = tmp / "stderr.txt";
  const std::string cmd = std::string(CDDS_BINARY) + " " + args + " > " +
                          (tmp / "stdout.txt").string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cdds_eval_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(EvalCli, SmokeEvalWritesEveryOutput) {
  const fs::path tmp = fresh_dir("smoke");
  const fs::path out = tmp / "out";
  const Result r = run_cdds("eval --controllers brs,vfh --world " + kSource +
                                "/worlds/eval/door_open.yaml --runs 2 --widths 0.81:0.91:0.1 "
                                "--threads 2 --out " + out.string(),
                            tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"results.csv", "table.md", "doors.csv", "doors.svg",
                        "trajectories/door_open.svg", "report.html"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  // (nominal + 2 widths) x 2 controllers x 2 runs, plus the header.
  const auto rows = lines(slurp(out / "results.csv"));
  EXPECT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0].rfind("controller,scenario,door_width,sweep,run,seed,outcome", 0), 0u);
  // 2 controllers x 2 widths, plus the header.
  EXPECT_EQ(lines(slurp(out / "doors.csv")).size(), 5u);
  const std::string table = slurp(out / "table.md");
  EXPECT_NE(table.find("| Test | Metric | brs | vfh |"), std::string::npos) << table;
  EXPECT_NE(table.find("| door_open | Average forward speed [m/s] |"), std::string::npos);
  EXPECT_NE(table.find(" ± "), std::string::npos);
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"))
      << "the report must not load anything from the network";
  EXPECT_NE(slurp(out / "trajectories/door_open.svg").find("<polyline"), std::string::npos);
}

TEST(EvalCli, BrsHitsTheWallAndVfhDoesNot) {
  const fs::path tmp = fresh_dir("wall");
  const fs::path out = tmp / "out";
  const Result r = run_cdds("eval --controllers brs,vfh --world " + kSource +
                                "/tests/eval/data/wall_ahead.yaml --runs 2 --out " + out.string(),
                            tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines(slurp(out / "results.csv"));
  ASSERT_EQ(rows.size(), 5u);
  for (size_t i = 1; i < rows.size(); ++i) {
    const bool brs = rows[i].rfind("brs,", 0) == 0;
    EXPECT_NE(rows[i].find(brs ? ",collision," : ",timeout,"), std::string::npos) << rows[i];
  }
}

TEST(EvalCli, TheFootprintGuardKeepsAJoystickPassThroughOffTheWalls) {
  // A residual zero actor drives as brs; with a guard in its file it must not hit anything,
  // where the bare pass-through does: a wall straight ahead, and door_open's jambs.
  const fs::path tmp = fresh_dir("guard");
  cdds::deploy::PolicyMeta meta;
  meta.action_mode = cdds::deploy::ActionMode::kResidual;
  const fs::path follow = tmp / "follow.h5", guarded = tmp / "guarded.h5";
  cdds::deploy::save_actor(follow.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  meta.guard = {0.1, 0.03, 2.0};
  cdds::deploy::save_actor(guarded.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  for (const std::string world :
       {"tests/eval/data/wall_ahead.yaml", "worlds/eval/door_open.yaml"}) {
    const fs::path out = tmp / fs::path(world).stem();
    const Result r = run_cdds("eval --controllers follow,guarded --policy follow=" +
                                  follow.string() + " --policy guarded=" + guarded.string() +
                                  " --world " + kSource + "/" + world +
                                  " --runs 4 --set eval.door_sweep=false --out " + out.string(),
                              tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    int follow_hits = 0, guarded_hits = 0, guarded_rows = 0;
    for (const std::string& row : lines(slurp(out / "results.csv"))) {
      const bool hit = row.find(",collision,") != std::string::npos;
      if (row.rfind("follow,", 0) == 0) follow_hits += hit;
      if (row.rfind("guarded,", 0) == 0) {
        ++guarded_rows;
        guarded_hits += hit;
      }
    }
    EXPECT_EQ(guarded_rows, 4) << world;
    EXPECT_GE(follow_hits, 1) << world;
    EXPECT_EQ(guarded_hits, 0) << world;
  }
}

TEST(EvalCli, BadInputIsAOneLineErrorWithExitCode2) {
  const fs::path tmp = fresh_dir("bad");
  Result r = run_cdds("eval --controllers brs --world " + kSource +
                          "/tests/eval/data/bad_world.yaml --out " + (tmp / "o").string(),
                      tmp);
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("bad_world.yaml:6: boxes.0.angel: unknown key"), std::string::npos)
      << r.err;

  r = run_cdds("eval --controllers brs --world " + kSource +
                   "/worlds/eval/door_open.yaml --set doors.0.width=wide --out " +
                   (tmp / "o").string(),
               tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("doors.0.width"), std::string::npos) << r.err;

  r = run_cdds("eval --controllers brs,nope --world " + kSource +
                   "/worlds/eval/door_open.yaml --out " + (tmp / "o").string(),
               tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;

  r = run_cdds("eval --controllers brs --world " + kSource +
                   "/worlds/eval/door_open.yaml --widths 0.9:0.8:0.1 --out " +
                   (tmp / "o").string(),
               tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--widths"), std::string::npos) << r.err;
}

TEST(EvalCli, CddsWithoutAPolicyNamesTheMissingFile) {
  const fs::path tmp = fresh_dir("nopolicy");
  // Run in `tmp`, which has no policies/ directory.
  const std::string cmd = "cd '" + tmp.string() + "' && '" + CDDS_BINARY +
                          "' eval --controllers cdds,brs --world " + kSource +
                          "/worlds/eval/door_open.yaml --out o 2> err.txt > /dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_NE(slurp(tmp / "err.txt").find("policies/cdds_default.h5"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "o" / "results.csv"));
}

TEST(EvalCli, CddsRunsAHandMadePolicyOnItsOwnLidar) {
  const fs::path tmp = fresh_dir("policy");
  // A zero actor: a = (0, 0), so by Eq. 4 it always asks for V = v_max / 2 and Omega = 0.
  cdds::deploy::PolicyMeta meta;
  meta.lidar_beams = 90;
  const auto model = cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta);
  const fs::path actor = tmp / "actor.h5";
  cdds::deploy::save_actor(actor.string(), model);
  const fs::path out = tmp / "out";
  const Result r = run_cdds("eval --controllers cdds,brs --policy " + actor.string() +
                                " --world " + kSource + "/worlds/eval/door_open.yaml --runs 1 "
                                "--widths 0.81:0.81:0.1 --out " + out.string(),
                            tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(out / "report.html").find("LiDAR of 90 beams"), std::string::npos);
  const auto rows = lines(slurp(out / "results.csv"));
  ASSERT_EQ(rows.size(), 5u);  // (nominal + 1 width) x 2 controllers
  EXPECT_EQ(rows[1].rfind("cdds,door_open,", 0), 0u);
}

TEST(EvalCli, CddsWithoutAPolicyUsesTheShippedOneFromTheRepositoryRoot) {
  const fs::path tmp = fresh_dir("shipped");
  ASSERT_TRUE(fs::exists(kSource + "/policies/cdds_default.h5"));
  const std::string cmd = "cd '" + kSource + "' && '" + CDDS_BINARY +
                          "' eval --controllers cdds --world worlds/eval/wall_follow.yaml --runs 1 "
                          "--out " + (tmp / "o").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_NE(slurp(tmp / "o" / "results.csv").find("cdds,wall_follow,"), std::string::npos);
}

TEST(EvalCli, NamedPoliciesJoinTheControllersAndAResidualZeroActorDrivesAsBrs) {
  const fs::path tmp = fresh_dir("named");
  // Two zero actors: by Eq. 4 "half" always asks for V = v_max / 2, Omega = 0; with the residual
  // mapping "follow" passes the driver's command through, so it must drive exactly as brs.
  cdds::deploy::PolicyMeta meta;
  const fs::path half = tmp / "half.h5", follow = tmp / "follow.h5";
  cdds::deploy::save_actor(half.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  meta.action_mode = cdds::deploy::ActionMode::kResidual;
  cdds::deploy::save_actor(follow.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  const fs::path out = tmp / "out";
  const Result r = run_cdds("eval --controllers brs --policy half=" + half.string() +
                                " --policy follow=" + follow.string() + " --world " + kSource +
                                "/worlds/eval/wall_follow.yaml --runs 2 --out " + out.string(),
                            tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = slurp(out / "table.md");
  EXPECT_NE(table.find("| brs | half | follow |"), std::string::npos) << table;
  std::vector<std::string> brs, follow_rows, half_rows;
  for (const std::string& row : lines(slurp(out / "results.csv"))) {
    const std::string rest = row.substr(row.find(',') + 1);
    if (row.rfind("brs,", 0) == 0) brs.push_back(rest);
    if (row.rfind("follow,", 0) == 0) follow_rows.push_back(rest);
    if (row.rfind("half,", 0) == 0) half_rows.push_back(rest);
  }
  ASSERT_EQ(brs.size(), 2u);
  EXPECT_EQ(follow_rows, brs);  // the same runs, value for value
  ASSERT_EQ(half_rows.size(), 2u);
  EXPECT_NE(half_rows, brs);

  // A field of view written as 3.14159265 in a config is the same sensor as pi...
  meta.lidar_fov = 3.14159265;
  const fs::path rounded = tmp / "rounded.h5";
  cdds::deploy::save_actor(rounded.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  const Result same = run_cdds("eval --controllers brs --policy " + half.string() +
                                   " --policy r=" + rounded.string() + " --world " + kSource +
                                   "/worlds/eval/wall_follow.yaml --runs 1 --out " +
                                   (tmp / "o1").string(),
                               tmp);
  EXPECT_EQ(same.code, 0) << same.err;
  // ... but policies trained on different sensors cannot share runs.
  meta.lidar_beams = 90;
  const fs::path other = tmp / "other.h5";
  cdds::deploy::save_actor(other.string(),
                           cdds::deploy::make_zero_actor({25, 8, 2}, {"relu", "linear"}, meta));
  const Result bad = run_cdds("eval --policy " + half.string() + " --policy b=" + other.string() +
                                  " --world " + kSource + "/worlds/eval/wall_follow.yaml --out " +
                                  (tmp / "o2").string(),
                              tmp);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("other.h5: its LiDAR or control period differs"), std::string::npos)
      << bad.err;
  const Result dup = run_cdds("eval --policy a=" + half.string() + " --policy a=" +
                                  follow.string() + " --out " + (tmp / "o3").string(),
                              tmp);
  EXPECT_EQ(dup.code, 2);
  EXPECT_NE(dup.err.find("\"a\" given twice"), std::string::npos) << dup.err;
}
