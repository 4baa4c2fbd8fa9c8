#include "cdds/eval/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "cdds/core/error.hpp"
#include "cdds/eval/plots.hpp"
#include "cdds/eval/svg.hpp"
#include "cdds/io/text_writers.hpp"

namespace cdds::eval {

namespace {

namespace fs = std::filesystem;

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One metric row of Table 2: a label and the formatted value for a summary.
struct MetricRow {
  std::string label;
  std::function<std::string(const Summary&)> value;
};

const char* kClearRow = "... with no obstacle within 1.5 m";

// The rows of a scenario with people, after the others (docs/evaluation.md, "People").
std::vector<MetricRow> people_rows() {
  return {
      {"Chair-caused collisions with people [runs]",
       [](const Summary& s) {
         return std::to_string(s.chair_caused) + "/" + std::to_string(s.runs);
       }},
      {"Person-caused contacts [all runs]",
       [](const Summary& s) { return std::to_string(s.person_caused); }},
      {"Least distance to a person [m]",
       [](const Summary& s) { return fixed(s.min_person_distance, 2); }},
      {"Time with a person within 0.45 m / 1.2 m [%]",
       [](const Summary& s) {
         return fixed(100 * s.intimate_share, 1) + " / " + fixed(100 * s.personal_share, 1);
       }},
      {"Time frozen while the user pushes [s]",
       [](const Summary& s) { return fixed(s.time_frozen, 1); }},
      {"People's walking lost [m]", [](const Summary& s) { return fixed(s.walking_lost, 2); }},
  };
}

std::vector<MetricRow> metric_rows(bool people) {
  std::vector<MetricRow> rows = {
      {"Average forward speed [m/s]", [](const Summary& s) { return fixed(s.avg_speed, 2); }},
      {"Jerkiness [rad/s^2]",
       [](const Summary& s) {
         return fixed(s.jerkiness.mean, 1) + " ± " + fixed(s.jerkiness.std, 1);
       }},
      {"Collisions [runs]",
       [](const Summary& s) {
         return std::to_string(s.collisions) + "/" + std::to_string(s.runs);
       }},
      {"Success [%]",
       [](const Summary& s) { return fixed(100.0 * s.successes / std::max(1, s.runs), 0); }},
      {"Time to goal [s]", [](const Summary& s) { return fixed(s.time_to_goal, 1); }},
      {"Intent deviation \\|V\\| [m/s] / \\|Ω\\| [rad/s]",
       [](const Summary& s) { return fixed(s.dev_v, 3) + " / " + fixed(s.dev_omega, 3); }},
      {kClearRow,
       [](const Summary& s) {
         return fixed(s.dev_v_clear, 3) + " / " + fixed(s.dev_omega_clear, 3);
       }},
  };
  if (people)
    for (MetricRow& r : people_rows()) rows.push_back(std::move(r));
  return rows;
}

bool any_people(const std::vector<Scenario>& scenarios) {
  for (const Scenario& s : scenarios)
    if (s.world->people.any()) return true;
  return false;
}

const Summary* find(const std::vector<Summary>& all, size_t scenario, size_t controller) {
  for (const Summary& s : all)
    if (s.scenario == scenario && s.controller == controller) return &s;
  return nullptr;
}

std::string html_table(const std::vector<Scenario>& scenarios, const EvalOptions& options,
                       const std::vector<Summary>& summaries) {
  std::string h = "<table>\n<tr><th>Test</th><th>Metric</th>";
  for (const std::string& c : options.controllers) h += "<th>" + xml_escape(c) + "</th>";
  h += "</tr>\n";
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const auto rows = metric_rows(scenarios[s].world->people.any());
    for (size_t r = 0; r < rows.size(); ++r) {
      h += "<tr>";
      if (r == 0)
        h += "<td rowspan=\"" + std::to_string(rows.size()) + "\">" +
             xml_escape(scenarios[s].name) + "</td>";
      std::string label = rows[r].label;
      for (size_t p; (p = label.find("\\|")) != std::string::npos;) label.replace(p, 2, "|");
      if (rows[r].label == kClearRow)
        label = "... with no obstacle within " + svg_num(options.clear_distance) + " m";
      h += "<td>" + xml_escape(label) + "</td>";
      for (size_t c = 0; c < options.controllers.size(); ++c) {
        const Summary* sm = find(summaries, s, c);
        h += "<td>" + xml_escape(sm ? rows[r].value(*sm) : "-") + "</td>";
      }
      h += "</tr>\n";
    }
  }
  return h + "</table>\n";
}

void write_results_csv(const std::string& path, const std::vector<Scenario>& scenarios,
                       const EvalOptions& options, const std::vector<JobResult>& results) {
  std::vector<std::string> columns = {
      "controller", "scenario", "door_width", "sweep", "run", "seed", "outcome", "success",
      "collisions", "end_time", "time_to_goal", "avg_speed", "jerkiness_mean", "jerkiness_std",
      "dev_v", "dev_omega", "dev_v_clear", "dev_omega_clear", "clear_steps", "path_length"};
  const bool people = any_people(scenarios);  // the people's columns only where there are some
  if (people)
    for (const char* c : {"chair_caused", "person_caused", "min_person_distance",
                          "intimate_share", "personal_share", "time_frozen", "walking_lost"})
      columns.push_back(c);
  io::CsvWriter csv(path, columns);
  for (const JobResult& r : results) {
    const Scenario& sc = scenarios[r.job.scenario];
    const RunMetrics& m = r.metrics;
    std::vector<std::string> row = {options.controllers[r.job.controller], sc.name,
             sc.world->doors.empty() ? "" : io::fmt_number(r.job.door_width),
             r.job.sweep ? "1" : "0", std::to_string(r.job.run),
             std::to_string(run_seed(options.seed, sc.name, r.job.run)),
             outcome_name(r.record.outcome), m.success ? "1" : "0",
             std::to_string(m.collisions), io::fmt_number(r.record.end_time),
             io::fmt_number(m.time_to_goal), io::fmt_number(m.avg_speed),
             io::fmt_number(m.jerkiness.mean), io::fmt_number(m.jerkiness.std),
             io::fmt_number(m.dev_v), io::fmt_number(m.dev_omega), io::fmt_number(m.dev_v_clear),
             io::fmt_number(m.dev_omega_clear), std::to_string(m.clear_steps),
             io::fmt_number(m.path_length)};
    if (people) {
      const bool here = sc.world->people.any();
      auto value = [&](double v) { return here ? io::fmt_number(v) : std::string(); };
      row.insert(row.end(), {here ? std::to_string(m.chair_caused) : "",
                             here ? std::to_string(m.person_caused) : "",
                             value(m.min_person_distance), value(m.intimate_share),
                             value(m.personal_share), value(m.time_frozen),
                             value(m.walking_lost)});
    }
    csv.row(row);
  }
}

void write_doors_csv(const std::string& path, const std::vector<Scenario>& scenarios,
                     const EvalOptions& options, const std::vector<DoorPoint>& points) {
  io::CsvWriter csv(path, {"scenario", "controller", "door_width", "runs", "successes",
                           "collisions", "success_rate"});
  for (const DoorPoint& p : points)
    csv.row({scenarios[p.scenario].name, options.controllers[p.controller],
             io::fmt_number(p.width), std::to_string(p.runs), std::to_string(p.successes),
             std::to_string(p.collisions), io::fmt_number(p.success_rate())});
}

// Per scenario and controller, the figures of the fault table (docs/evaluation.md, "Faults").
void write_faults_csv(const std::string& path, const std::vector<Scenario>& scenarios,
                      const EvalOptions& options, const std::vector<JobResult>& results) {
  io::CsvWriter csv(path, {"faults", "controller", "scenario", "door_width", "runs", "successes",
                           "collisions", "avg_speed", "steps", "guarded_steps"});
  const std::string faults = describe_faults(options.faults);
  for (size_t s = 0; s < scenarios.size(); ++s) {
    for (size_t c = 0; c < options.controllers.size(); ++c) {
      int runs = 0, successes = 0, collisions = 0;
      double speed = 0;
      size_t steps = 0, guarded = 0;
      for (const JobResult& r : results) {
        if (r.job.scenario != s || r.job.controller != c || r.job.sweep) continue;
        ++runs;
        successes += r.metrics.success ? 1 : 0;
        collisions += r.metrics.collisions;
        speed += r.metrics.avg_speed;
        steps += r.record.steps.size();
        guarded += r.metrics.guarded_steps;
      }
      csv.row({faults, options.controllers[c], scenarios[s].name,
               scenarios[s].world->doors.empty() ? "" : io::fmt_number(scenarios[s].nominal_width),
               std::to_string(runs), std::to_string(successes), std::to_string(collisions),
               io::fmt_number(runs ? speed / runs : 0.0), std::to_string(steps),
               std::to_string(guarded)});
    }
  }
}

std::string css() {
  return "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
         "table{border-collapse:collapse;margin:1em 0}"
         "td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
         "th{background:#eee}code{background:#f4f4f4;padding:1px 4px}"
         "figure{margin:1.5em 0}figcaption{font-weight:bold;margin-bottom:.3em}";
}

}  // namespace

std::string table_markdown(const std::vector<Scenario>& scenarios, const EvalOptions& options,
                           const std::vector<Summary>& summaries) {
  std::string md = "| Test | Metric |";
  std::string rule = "|---|---|";
  for (const std::string& c : options.controllers) {
    md += " " + c + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const auto rows = metric_rows(scenarios[s].world->people.any());
    for (size_t r = 0; r < rows.size(); ++r) {
      std::string label = rows[r].label;
      if (rows[r].label == kClearRow)
        label = "... with no obstacle within " + svg_num(options.clear_distance) + " m";
      md += "| " + (r == 0 ? scenarios[s].name : std::string()) + " | " + label + " |";
      for (size_t c = 0; c < options.controllers.size(); ++c) {
        const Summary* sm = find(summaries, s, c);
        md += " " + (sm ? rows[r].value(*sm) : std::string("-")) + " |";
      }
      md += "\n";
    }
  }
  md += "\nMeans over " + std::to_string(options.runs) +
        " runs per cell (door scenarios at the width of their world file). Jerkiness: mean ± std "
        "of |Δ wheel command| / Δt over both wheels and every step (Eq. 9, see "
        "docs/evaluation.md). Intent deviation: mean |V_ref − V_user| / |Ω_ref − Ω_user|.\n";
  if (options.faults.any()) md += "\nFaults: `" + describe_faults(options.faults) + "`.\n";
  return md;
}

std::vector<std::string> write_outputs(const std::string& dir,
                                       const std::vector<Scenario>& scenarios,
                                       const EvalOptions& options,
                                       const std::vector<JobResult>& results,
                                       const std::string& command) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "trajectories", ec);
  if (ec) throw RuntimeError(dir + ": cannot create the output directory: " + ec.message());
  std::vector<std::string> files;
  auto path = [&](const std::string& name) {
    files.push_back((fs::path(dir) / name).string());
    return files.back();
  };

  write_results_csv(path("results.csv"), scenarios, options, results);
  const std::vector<Summary> summaries =
      summarise(results, scenarios.size(), options.controllers.size());
  io::write_text_atomic(path("table.md"), table_markdown(scenarios, options, summaries));
  write_faults_csv(path("faults.csv"), scenarios, options, results);
  if (!options.faults.yaml.empty()) io::write_text_atomic(path("faults.yaml"), options.faults.yaml);

  const std::vector<DoorPoint> points = door_points(results);
  std::string doors;
  if (!points.empty()) {
    write_doors_csv(path("doors.csv"), scenarios, options, points);
    doors = doors_svg(scenarios, options, points);
    io::write_text_atomic(path("doors.svg"), doors);
  }

  std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>cdds eval</title>"
                     "<style>" + css() + "</style></head><body>\n<h1>cdds evaluation</h1>\n";
  html += "<p><code>" + xml_escape(command) + "</code></p>\n<p>" +
          std::to_string(options.runs) + " runs per controller and scenario, base seed " +
          std::to_string(options.seed) + ", LiDAR of " + std::to_string(options.lidar.beams) +
          " beams, control period " + svg_num(options.chair.control_period, 3) +
          " s. Per-run values: <a href=\"results.csv\">results.csv</a>" +
          (points.empty() ? "" : ", door sweep: <a href=\"doors.csv\">doors.csv</a>") + ".</p>\n";
  if (options.faults.any())
    html += "<p>Faults (<a href=\"faults.yaml\">faults.yaml</a>, per scenario: <a "
            "href=\"faults.csv\">faults.csv</a>): <code>" +
            xml_escape(describe_faults(options.faults)) + "</code></p>\n";
  html += "<h2>Results (paper Table 2 layout)</h2>\n" + html_table(scenarios, options, summaries);
  html += "<p>Jerkiness: mean ± std of |Δ wheel command| / Δt over both wheels (rad/s²). "
          "Intent deviation: mean |V_ref − V_user| / |Ω_ref − Ω_user|.</p>\n";
  if (!doors.empty())
    html += "<h2>Door passages (paper Fig. 10)</h2>\n<figure>" + doors + "</figure>\n";
  html += "<h2>Trajectories</h2>\n";
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const std::string svg = trajectories_svg(scenarios, s, options, results);
    io::write_text_atomic(path("trajectories/" + scenarios[s].name + ".svg"), svg);
    std::string links;
    for (const int k : pictured_runs(scenarios, s, options, results)) {
      const std::string name = scenarios[s].name + ".run" + std::to_string(k) + ".svg";
      io::write_text_atomic(path("trajectories/" + name),
                            run_svg(scenarios, s, k, options, results));
      links += std::string(links.empty() ? "" : ", ") + "<a href=\"trajectories/" +
               xml_escape(name) + "\">run " + std::to_string(k) + "</a>";
    }
    for (const int k : people_pictured_runs(scenarios, s, options, results))
      for (size_t c = 0; c < options.controllers.size(); ++c) {
        std::string controller = options.controllers[c];
        for (char& ch : controller)
          if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
        const std::string name =
            scenarios[s].name + ".run" + std::to_string(k) + "." + controller + ".svg";
        io::write_text_atomic(path("trajectories/" + name),
                              people_run_svg(scenarios, s, k, c, options, results));
        links += std::string(links.empty() ? "" : ", ") + "<a href=\"trajectories/" +
                 xml_escape(name) + "\">run " + std::to_string(k) + " " +
                 xml_escape(options.controllers[c]) + "</a>";
      }
    html += "<figure><figcaption>" + xml_escape(scenarios[s].name) + " (" +
            xml_escape(scenarios[s].file) + ")" +
            (scenarios[s].world->random_boxes.enabled()
                 ? ". Boxes are drawn anew in every run, shaded by how many runs had one there"
                 : "") +
            (links.empty() ? ""
             : scenarios[s].world->people.any()
                 ? ". The people of run 0 and of the runs with a collision, per controller: " + links
                 : ". Runs with a collision, each with its boxes: " + links) +
            "</figcaption>" + svg + "</figure>\n";
  }
  html += "</body></html>\n";
  io::write_text_atomic(path("report.html"), html);
  return files;
}

}  // namespace cdds::eval
