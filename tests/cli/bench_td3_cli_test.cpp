// `cdds bench td3`: any hidden layers and observation size, a per-phase profile whose phases
// cover the iteration, and the measured sgemm peak the share is taken of.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "support/run_command.hpp"

namespace {

using cdds::test::run_cdds;

TEST(BenchTd3Cli, HiddenLayersProfileAndPeak) {
  const auto r = run_cdds("bench td3 --preset small --hidden 48,40 --obs-dim 30 --batch 32 "
                          "--iters 20 --runs 1 --threads 1 --profile --peak-n 256");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("actor  30-48-40-2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("critic 30-48-40-1 (relu, relu, identity), +2 inputs at layer 0"),
            std::string::npos)
      << r.output;
  for (const char* phase : {"sampling", "target (actor' and twin Q')",
                            "critics forward and backward", "critics clip and Adam",
                            "actor through Q1", "actor Adam and soft updates"}) {
    EXPECT_NE(r.output.find(phase), std::string::npos) << phase << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("10 of 20 ran them"), std::string::npos) << r.output;  // delay 2
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.output, m,
                        std::regex("peak: 256\\^3 sgemm \\((OpenBLAS|Eigen)\\) on 1 threads "
                                   "([0-9.]+) GFLOP/s, ordered_gemm in L1 \\([a-z0-9]+\\) "
                                   "([0-9.]+) GFLOP/s; this is [0-9]+ % of the higher")))
      << r.output;
  EXPECT_GT(std::stod(m[2]), 0.0);
  EXPECT_GT(std::stod(m[3]), 0.0);
  EXPECT_NE(r.output.find("products eigen\n"), std::string::npos) << r.output;
}

TEST(BenchTd3Cli, OrderedProductsNameTheirInstructionSet) {
  const auto r = run_cdds("bench td3 --preset small --hidden 24 --batch 16 --iters 4 --runs 1 "
                          "--threads 1 --products ordered --peak-n 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(
      std::regex_search(r.output, std::regex("products ordered on (avx512|avx2|portable)\n")))
      << r.output;
  const auto bad = run_cdds("bench td3 --products blas --iters 1 --runs 1 --peak-n 0");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--products"), std::string::npos) << bad.output;
}

TEST(BenchTd3Cli, BadLayersAreErrors) {
  const auto r = run_cdds("bench td3 --hidden 64,0 --iters 1 --runs 1 --peak-n 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--hidden"), std::string::npos) << r.output;
}

}  // namespace
