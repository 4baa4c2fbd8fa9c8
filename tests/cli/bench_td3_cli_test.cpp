// `cdds bench td3`: any hidden layers and observation size, a per-phase profile whose phases
// cover the iteration, and the measured sgemm peak the share is taken of, with OpenBLAS's own
// choice of kernel.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <string>

#include "support/run_command.hpp"

namespace {

using cdds::test::run_cdds;
using cdds::test::run_command;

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
                        std::regex("peak: 256\\^3 sgemm \\((OpenBLAS [A-Za-z0-9]+|Eigen)\\) on 1 "
                                   "threads ([0-9.]+) GFLOP/s, ordered_gemm in L1 \\([a-z0-9]+\\) "
                                   "([0-9.]+) GFLOP/s; this is [0-9]+ % of the sgemm, [0-9]+ % of "
                                   "the higher")))
      << r.output;
  EXPECT_GT(std::stod(m[2]), 0.0);
  EXPECT_GT(std::stod(m[3]), 0.0);
  EXPECT_NE(r.output.find("products eigen\n"), std::string::npos) << r.output;
}

// The kernel OpenBLAS picks for this CPU in an environment without the guard variables, asked
// of the library loaded into this (test) process with both unset; "" without OpenBLAS.
std::string openblas_core_in_a_clean_environment() {
  unsetenv("OPENBLAS_CORETYPE");
  unsetenv("OPENBLAS_L2_SIZE");
  void* blas = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_LOCAL);
  if (blas == nullptr) return "";
  using CoreName = const char* (*)();
  auto core_name = reinterpret_cast<CoreName>(dlsym(blas, "openblas_get_corename"));
  return core_name != nullptr && core_name() != nullptr ? core_name() : "";
}

// The peak's OpenBLAS runs with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset, whatever cdds was
// started with, and names the kernel it chose. Prescott (SSE3), which OpenBLAS's dynamic builds
// honour when asked for it, stands for a guard no current CPU would pick by itself.
TEST(BenchTd3Cli, ThePeaksOpenBlasRunsWithoutTheGuardVariablesAndNamesItsCore) {
  const std::string core = openblas_core_in_a_clean_environment();
  if (core.empty()) GTEST_SKIP() << "no libopenblas.so.0 (libopenblas-dev)";
  const auto r = run_command(std::string("cd '") + CDDS_SOURCE_DIR +
                             "' && OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 '" + CDDS_BINARY +
                             "' bench td3 --preset small --hidden 16 --batch 8 --iters 2 --runs 1 "
                             "--threads 1 --peak-n 64");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(OPENBLAS_CORETYPE=Prescott OPENBLAS_L2_SIZE=512 unset for OpenBLAS)"),
            std::string::npos)
      << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("sgemm \\(OpenBLAS ([A-Za-z0-9]+)\\)")))
      << r.output;
  EXPECT_EQ(m[1].str(), core) << r.output;
  EXPECT_NE(m[1].str(), "Prescott") << r.output;
  // Without the variables nothing is said to be unset.
  const auto clean = run_command(std::string("cd '") + CDDS_SOURCE_DIR +
                                 "' && env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE '" +
                                 CDDS_BINARY +
                                 "' bench td3 --preset small --hidden 16 --batch 8 --iters 2 "
                                 "--runs 1 --threads 1 --peak-n 64");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  EXPECT_EQ(clean.output.find("unset for OpenBLAS"), std::string::npos) << clean.output;
  EXPECT_NE(clean.output.find("sgemm (OpenBLAS " + core + ")"), std::string::npos) << clean.output;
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
