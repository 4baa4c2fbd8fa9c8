// The evaluation's output directory:
//   results.csv                one row per controller x scenario x run (sweep runs included,
//                              with their door width)
//   table.md                   the paper's Table 2 layout: a block of metric rows per scenario, a
//                              column per controller
//   doors.csv, doors.svg       success rate against door width (door scenarios only)
//   trajectories/<name>.svg    paths per scenario
//   report.html                all of the above on one page, SVGs inlined (works offline)
#pragma once

#include <string>
#include <vector>

#include "cdds/eval/runner.hpp"
#include "cdds/eval/summary.hpp"

namespace cdds::eval {

// Table 2 as Markdown (mean values; mean +- std for jerkiness; success, time to goal and
// user-intent deviation added).
std::string table_markdown(const std::vector<Scenario>& scenarios, const EvalOptions& options,
                           const std::vector<Summary>& summaries);

// Writes every output file into `dir` (created if needed) and returns their paths. `command` is
// the command line, recorded in the report.
std::vector<std::string> write_outputs(const std::string& dir,
                                       const std::vector<Scenario>& scenarios,
                                       const EvalOptions& options,
                                       const std::vector<JobResult>& results,
                                       const std::string& command);

}  // namespace cdds::eval
