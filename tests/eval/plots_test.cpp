#include "cdds/eval/plots.hpp"

#include <gtest/gtest.h>

#include <string>

#include "cdds/control/make_controller.hpp"
#include "cdds/eval/scenario.hpp"
#include "eval_options.hpp"

using namespace cdds::eval;
using cdds::test::eval_options;

namespace {

const std::string kData = std::string(CDDS_SOURCE_DIR) + "/tests/eval/data/";

std::vector<JobResult> evaluate(const std::vector<Scenario>& sc, const EvalOptions& o) {
  return run_evaluation(sc, o, [](const std::string& name) {
    return cdds::control::make_controller(name);
  });
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Plots, ARandomBoxWorldPicturesEveryRunWithACollisionWithItsOwnBoxes) {
  const std::vector<Scenario> sc{load_scenario(kData + "boxes_ahead.yaml", {})};
  const EvalOptions o = eval_options({"brs", "vfh"}, 8);
  const auto results = evaluate(sc, o);
  std::vector<int> collided;  // results are controller-major: brs's runs 0-7, then vfh's
  for (const JobResult& r : results) {
    if (r.job.controller == 0 && r.record.outcome == Outcome::kCollision)
      collided.push_back(r.job.run);
    if (r.job.controller == 1) {  // vfh never collides here, so brs alone decides
      ASSERT_NE(r.record.outcome, Outcome::kCollision) << "vfh run " << r.job.run;
    }
  }
  ASSERT_FALSE(collided.empty());
  ASSERT_LT(collided.size(), 8u);  // the test needs runs of both kinds
  EXPECT_EQ(pictured_runs(sc, 0, o, results), collided);

  const size_t walls = sc[0].world->obstacles.size();  // the four boundary walls
  const int run = collided.front();
  const std::string one = run_svg(sc, 0, run, o, results);
  const size_t run_boxes = results[static_cast<size_t>(run)].record.random_boxes.size();
  EXPECT_EQ(count(one, "<polygon"), walls + run_boxes);
  EXPECT_EQ(count(one, "<polyline"), 2u + 1u);  // a path per controller, and the route
  EXPECT_NE(one.find("brs (collision)"), std::string::npos);
  EXPECT_NE(one.find("run " + std::to_string(run)), std::string::npos);

  // The scenario's picture draws the boxes of all eight runs, faintly.
  size_t boxes = 0;
  for (int k = 0; k < 8; ++k) boxes += results[static_cast<size_t>(k)].record.random_boxes.size();
  const std::string all = trajectories_svg(sc, 0, o, results);
  EXPECT_EQ(count(all, "fill-opacity="), boxes);
  EXPECT_EQ(count(all, "<polygon"), walls + boxes);
}

TEST(Plots, AFixedWorldHasNoRunPictures) {
  const std::vector<Scenario> sc{load_scenario(kData + "wall_ahead.yaml", {})};
  const EvalOptions o = eval_options({"brs"}, 2);
  const auto results = evaluate(sc, o);
  ASSERT_EQ(results[0].record.outcome, Outcome::kCollision);
  EXPECT_TRUE(pictured_runs(sc, 0, o, results).empty());
  EXPECT_EQ(count(trajectories_svg(sc, 0, o, results), "fill-opacity="), 0u);
}
