// `cdds bench inference` end to end: the table, --policy with a saved actor, bad arguments.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cdds/deploy/actor_model.hpp"
#include "random_actor.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result run_cdds(const std::string& args) {
  Result r;
  const std::string cmd = std::string(CDDS_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(BenchInferenceCli, RandomPaperActorPrintsTheTable) {
  const Result r = run_cdds("bench inference --random-paper --calls 200 --warmup 10 --runs 3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("25-800-600-400-400-2 (relu,relu,relu,relu,tanh)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("p99 ms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("median"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("latency: "), std::string::npos) << r.output;
}

TEST(BenchInferenceCli, TimesASavedActor) {
  const fs::path path =
      fs::temp_directory_path() / ("cdds_bench_cli_" + std::to_string(::getpid()) + ".h5");
  cdds::deploy::save_actor(path.string(), cdds::deploy::testing::random_actor(
                                              {25, 32, 2}, {"relu", "tanh"}, 2));
  const Result r = run_cdds("bench inference --policy " + path.string() + " --calls 100");
  fs::remove(path);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("25-32-2 (relu,tanh)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(path.string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("footprint guard"), std::string::npos) << r.output;  // it has none
}

TEST(BenchInferenceCli, SaysHowOftenTheGuardActed) {
  const std::string shipped = std::string(CDDS_SOURCE_DIR) + "/policies/cdds_default.h5";
  const Result r = run_cdds("bench inference --policy " + shipped + " --calls 200");
  ASSERT_EQ(r.code, 0) << r.output;
  const size_t at = r.output.find("footprint guard: changed ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const double percent = std::stod(r.output.substr(at + 25));
  EXPECT_GT(percent, 0.0) << r.output;  // random scans put points next to the chair
  EXPECT_LE(percent, 100.0) << r.output;
}

TEST(BenchInferenceCli, BadArgumentsExitWithCodeTwo) {
  Result r = run_cdds("bench inference");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exactly one of --policy FILE and --random-paper"), std::string::npos)
      << r.output;
  r = run_cdds("bench inference --random-paper --calls 10");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--calls"), std::string::npos) << r.output;
  const fs::path bad =
      fs::temp_directory_path() / ("cdds_bench_cli_bad_" + std::to_string(::getpid()) + ".h5");
  std::ofstream(bad) << "not hdf5\n";
  r = run_cdds("bench inference --policy " + bad.string());
  fs::remove(bad);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ": not a readable HDF5 file"), std::string::npos)
      << r.output;
}

}  // namespace
