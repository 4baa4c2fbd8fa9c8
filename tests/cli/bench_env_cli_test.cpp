// `cdds bench env --people`: one line per count of people, each rate a share of the rate
// without people (nothing is timed against a threshold here: the figures are benchmarks').
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "support/run_command.hpp"

namespace {

using cdds::test::run_cdds;

TEST(BenchEnvCli, ComparesCountsOfPeople) {
  const auto r = run_cdds("bench env --people 0,5 --steps 300 --repeats 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("people 0: "), std::string::npos) << r.output;
  const size_t at = r.output.find("people 5: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  double rate = 0, us = 0, share = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at, "people 5: %lf steps per CPU-second (%lf us/step), %lf of the rate",
                        &rate, &us, &share), 3) << r.output;
  EXPECT_GT(rate, 0);
  EXPECT_GT(share, 0);
}

TEST(BenchEnvCli, ABadCountIsAnError) {
  EXPECT_EQ(run_cdds("bench env --people 0,-3 --steps 10").exit_code, 2);
}

}  // namespace
