// The evaluation options the eval tests run with: the given controllers and runs, base seed 7,
// everything else the default.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cdds/eval/runner.hpp"

namespace cdds::test {

inline eval::EvalOptions eval_options(std::vector<std::string> controllers, int runs) {
  eval::EvalOptions o;
  o.controllers = std::move(controllers);
  o.runs = runs;
  o.seed = 7;
  return o;
}

}  // namespace cdds::test
