#include "cdds/eval/plots.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "cdds/eval/svg.hpp"

namespace cdds::eval {

namespace {

constexpr double kLegendHeight = 28;  // px above a map for the legend
constexpr double kMarkSpacing = 0.3;  // m, a person's time marks at least this far apart

void draw_rects(Svg& svg, const PlotFrame& f, const std::vector<sim::Rect>& rects,
                const std::string& style) {
  for (const sim::Rect& r : rects) {
    SvgPoints pts;
    for (const sim::Vec2& c : r.corners()) pts.push_back({f.px(c.x), f.py(c.y)});
    svg.polygon(pts, style);
  }
}

void draw_world(Svg& svg, const PlotFrame& f, const sim::WorldSpec& w) {
  svg.rect(f.px(0), f.py(w.height), f.px(w.width) - f.px(0), f.py(0) - f.py(w.height),
           R"(fill="#ffffff" stroke="none")");
  if (w.goal.kind == sim::GoalSpec::Kind::kDisc) {
    svg.circle(f.px(w.goal.center.x), f.py(w.goal.center.y), w.goal.radius * f.scale_x(),
               R"(fill="#c7e9c0" stroke="#41ab5d" stroke-width="1")");
  } else if (w.goal.kind == sim::GoalSpec::Kind::kRect) {
    svg.rect(f.px(w.goal.lo.x), f.py(w.goal.hi.y), (w.goal.hi.x - w.goal.lo.x) * f.scale_x(),
             (w.goal.hi.y - w.goal.lo.y) * f.scale_x(),
             R"(fill="#c7e9c0" stroke="#41ab5d" stroke-width="1")");
  }
  for (const auto* rects : {&w.obstacles, &w.narrowest_door_pieces})  // random doors at narrowest
    draw_rects(svg, f, *rects, R"(fill="#555555" stroke="none")");
  SvgPoints route;
  for (const sim::Vec2& p : w.route) route.push_back({f.px(p.x), f.py(p.y)});
  svg.polyline(route, R"(fill="none" stroke="#999999" stroke-width="1.5" stroke-dasharray="6,4")");
  for (const auto& [x, y] : route) svg.circle(x, y, 2.5, R"(fill="#999999")");
  if (w.start.fixed) {
    const sim::Pose& s = w.start.pose;
    const double x = f.px(s.x), y = f.py(s.y);
    svg.circle(x, y, 4, R"(fill="none" stroke="#000000" stroke-width="1.5")");
    svg.line(x, y, x + 12 * std::cos(s.theta), y - 12 * std::sin(s.theta),
             R"(stroke="#000000" stroke-width="1.5")");
    svg.text(x + 6, y + 14, "A", R"(font-weight="bold")");
  }
  const double gx = w.goal.kind == sim::GoalSpec::Kind::kDisc ? w.goal.center.x
                                                              : (w.goal.lo.x + w.goal.hi.x) / 2;
  const double gy = w.goal.kind == sim::GoalSpec::Kind::kDisc ? w.goal.center.y
                                                              : (w.goal.lo.y + w.goal.hi.y) / 2;
  if (w.goal.kind != sim::GoalSpec::Kind::kNone)
    svg.text(f.px(gx) - 4, f.py(gy) + 4, "B", R"(font-weight="bold")");
}

// A map of the scenario's world, with room for the legend above it.
struct MapPlot {
  Svg svg;
  PlotFrame frame;
};

MapPlot map_plot(const sim::WorldSpec& w) {
  const double margin = 0.3;  // m around the arena
  const double max_px = 720;
  const double scale = max_px / std::max(w.width + 2 * margin, w.height + 2 * margin);
  const double map_w = (w.width + 2 * margin) * scale, map_h = (w.height + 2 * margin) * scale;
  Svg svg(std::max(map_w, 360.0), map_h + kLegendHeight);
  svg.rect(0, 0, svg.width(), svg.height(), R"(fill="#eeeeee")");
  const PlotFrame f(-margin, w.width + margin, -margin, w.height + margin, 0, kLegendHeight,
                    svg.width(), map_h, true);
  return {std::move(svg), f};
}

void draw_run(Svg& svg, const PlotFrame& f, const JobResult& r, const std::string& colour) {
  SvgPoints path;
  for (const StepRecord& s : r.record.steps) path.push_back({f.px(s.x), f.py(s.y)});
  svg.polyline(path, "fill=\"none\" stroke=\"" + colour +
                         "\" stroke-width=\"1.5\" stroke-opacity=\"0.7\"");
  if (r.record.outcome == Outcome::kCollision)
    svg.cross(f.px(r.record.collision_x), f.py(r.record.collision_y), 5,
              R"(stroke="#d62728" stroke-width="2.5")");
}

// The legend: a line per controller with its label, then the collision cross; returns the x
// after it.
double draw_legend(Svg& svg, const EvalOptions& options, const std::vector<std::string>& labels) {
  double x = 8;
  for (size_t c = 0; c < options.controllers.size(); ++c) {
    svg.line(x, 14, x + 20, 14,
             "stroke=\"" + series_colour(options.controllers[c], c) + "\" stroke-width=\"3\"");
    svg.text(x + 25, 18, labels[c], "");
    x += 40 + 7.0 * labels[c].size();
  }
  svg.cross(x + 5, 14, 5, R"(stroke="#d62728" stroke-width="2.5")");
  svg.text(x + 15, 18, "collision", "");
  return x + 80;
}

bool nominal_run_of(const JobResult& r, size_t scenario) {
  return r.job.scenario == scenario && !r.job.sweep;
}

}  // namespace

std::string trajectories_svg(const std::vector<Scenario>& scenarios, size_t index,
                             const EvalOptions& options, const std::vector<JobResult>& results) {
  const sim::WorldSpec& w = *scenarios[index].world;
  MapPlot m = map_plot(w);
  draw_world(m.svg, m.frame, w);
  // Random boxes differ between runs (never between controllers): each run's are drawn faintly,
  // so that the shade shows where boxes stood in how many runs.
  const bool random = w.random_boxes.enabled();
  if (random) {
    const double opacity = std::clamp(1.5 / options.runs, 0.04, 0.5);
    const std::string style = "fill=\"#555555\" fill-opacity=\"" + svg_num(opacity, 3) +
                              "\" stroke=\"none\"";
    for (const JobResult& r : results)
      if (nominal_run_of(r, index) && r.job.controller == 0)
        draw_rects(m.svg, m.frame, r.record.random_boxes, style);
  }

  std::vector<int> collisions(options.controllers.size(), 0), runs(options.controllers.size(), 0);
  for (const JobResult& r : results) {
    if (!nominal_run_of(r, index)) continue;
    draw_run(m.svg, m.frame, r, series_colour(options.controllers[r.job.controller],
                                              r.job.controller));
    ++runs[r.job.controller];
    if (r.record.outcome == Outcome::kCollision) ++collisions[r.job.controller];
  }
  std::vector<std::string> labels;
  for (size_t c = 0; c < options.controllers.size(); ++c)
    labels.push_back(options.controllers[c] + " (" + std::to_string(collisions[c]) + "/" +
                     std::to_string(runs[c]) + " collided)");
  const double x = draw_legend(m.svg, options, labels);
  const std::string note = "grey: boxes, drawn anew in every run";
  if (random && x + 7.0 * note.size() <= m.svg.width()) m.svg.text(x, 18, note, "");
  return m.svg.str();
}

std::vector<int> pictured_runs(const std::vector<Scenario>& scenarios, size_t index,
                               const EvalOptions& options, const std::vector<JobResult>& results) {
  std::vector<int> out;
  if (!scenarios[index].world->random_boxes.enabled()) return out;
  std::vector<bool> collided(static_cast<size_t>(options.runs), false);
  for (const JobResult& r : results)
    if (nominal_run_of(r, index) && r.record.outcome == Outcome::kCollision)
      collided[static_cast<size_t>(r.job.run)] = true;
  for (int k = 0; k < options.runs && out.size() < kMaxRunPictures; ++k)
    if (collided[static_cast<size_t>(k)]) out.push_back(k);
  return out;
}

std::string run_svg(const std::vector<Scenario>& scenarios, size_t index, int run,
                    const EvalOptions& options, const std::vector<JobResult>& results) {
  const sim::WorldSpec& w = *scenarios[index].world;
  MapPlot m = map_plot(w);
  draw_world(m.svg, m.frame, w);
  std::vector<std::string> labels(options.controllers.size());
  bool boxes_drawn = false;
  for (const JobResult& r : results) {
    if (!nominal_run_of(r, index) || r.job.run != run) continue;
    if (!boxes_drawn)
      draw_rects(m.svg, m.frame, r.record.random_boxes, R"(fill="#555555" stroke="none")");
    boxes_drawn = true;
    draw_run(m.svg, m.frame, r, series_colour(options.controllers[r.job.controller],
                                              r.job.controller));
    labels[r.job.controller] = options.controllers[r.job.controller] + " (" +
                               outcome_name(r.record.outcome) + ")";
  }
  const double x = draw_legend(m.svg, options, labels);
  m.svg.text(x, 18, "run " + std::to_string(run), R"(font-weight="bold")");
  return m.svg.str();
}

std::vector<int> people_pictured_runs(const std::vector<Scenario>& scenarios, size_t index,
                                      const EvalOptions& options,
                                      const std::vector<JobResult>& results) {
  std::vector<int> out;
  if (!scenarios[index].world->people.any()) return out;
  std::vector<bool> collided(static_cast<size_t>(options.runs), false);
  for (const JobResult& r : results)
    if (nominal_run_of(r, index) && r.record.outcome == Outcome::kCollision)
      collided[static_cast<size_t>(r.job.run)] = true;
  for (int k = 0; k < options.runs && out.size() < kMaxRunPictures; ++k)
    if (k == 0 || collided[static_cast<size_t>(k)]) out.push_back(k);
  return out;
}

std::string people_run_svg(const std::vector<Scenario>& scenarios, size_t index, int run,
                           size_t controller, const EvalOptions& options,
                           const std::vector<JobResult>& results) {
  const sim::WorldSpec& w = *scenarios[index].world;
  MapPlot m = map_plot(w);
  draw_world(m.svg, m.frame, w);
  const JobResult* found = nullptr;
  for (const JobResult& r : results)
    if (nominal_run_of(r, index) && r.job.run == run && r.job.controller == controller) found = &r;
  const std::string name = options.controllers[controller];
  const std::string colour = series_colour(name, controller);
  if (!found) return m.svg.str();
  const RunRecord& rec = found->record;
  draw_rects(m.svg, m.frame, rec.random_boxes, R"(fill="#555555" stroke="none")");
  const double end = std::max(rec.end_time, 1e-9);
  auto opacity = [&](double t) { return svg_num(0.15 + 0.85 * std::clamp(t / end, 0.0, 1.0), 2); };
  auto mark = [&](double x, double y, double t, const std::string& fill) {
    m.svg.circle(x, y, 2.5, "fill=\"" + fill + "\"");
    m.svg.text(x + 3, y - 3, svg_num(t, 0), R"(font-size="9" fill="#333333")");
  };
  // The people, each a path of segments fading in with time.
  // (A person standing still gets one mark, at the time they were first there.)
  std::map<int, std::vector<const PersonSample*>> by_person;
  for (const PersonSample& p : rec.people_path) by_person[p.id].push_back(&p);
  const std::string person_colour = "#7b3294";
  for (const auto& [id, path] : by_person) {
    double next_mark = std::ceil(path.front()->t / kTimeMark) * kTimeMark;
    double marked_x = 1e30, marked_y = 1e30;
    for (size_t i = 0; i < path.size(); ++i) {
      const PersonSample& a = *path[i];
      if (i + 1 < path.size()) {
        const PersonSample& b = *path[i + 1];
        m.svg.line(m.frame.px(a.x), m.frame.py(a.y), m.frame.px(b.x), m.frame.py(b.y),
                   "stroke=\"" + person_colour + "\" stroke-width=\"2\" stroke-opacity=\"" +
                       opacity(a.t) + "\"");
      }
      if (a.t + 1e-6 >= next_mark) {
        if (std::hypot(a.x - marked_x, a.y - marked_y) > kMarkSpacing) {
          mark(m.frame.px(a.x), m.frame.py(a.y), next_mark, person_colour);
          marked_x = a.x;
          marked_y = a.y;
        }
        next_mark += kTimeMark;
      }
    }
  }
  // The chair, the same way.
  double next_mark = 0;
  for (size_t i = 0; i < rec.steps.size(); ++i) {
    const StepRecord& a = rec.steps[i];
    if (i + 1 < rec.steps.size()) {
      const StepRecord& b = rec.steps[i + 1];
      m.svg.line(m.frame.px(a.x), m.frame.py(a.y), m.frame.px(b.x), m.frame.py(b.y),
                 "stroke=\"" + colour + "\" stroke-width=\"2.5\" stroke-opacity=\"" +
                     opacity(a.t) + "\"");
    }
    if (a.t + 1e-6 >= next_mark) {
      mark(m.frame.px(a.x), m.frame.py(a.y), next_mark, colour);
      next_mark += kTimeMark;
    }
  }
  if (rec.outcome == Outcome::kCollision)
    m.svg.cross(m.frame.px(rec.collision_x), m.frame.py(rec.collision_y), 5,
                R"(stroke="#d62728" stroke-width="2.5")");
  std::string label = "run " + std::to_string(run) + ", " + name + ": " + outcome_name(rec.outcome) +
                      (rec.person_collision ? " (chair-caused, a person)" : "") + ", " +
                      std::to_string(rec.person_caused) + " person-caused contact" +
                      (rec.person_caused == 1 ? "" : "s");
  m.svg.line(8, 14, 28, 14, "stroke=\"" + colour + "\" stroke-width=\"3\"");
  m.svg.text(33, 18, label, "");
  const double x = 45 + 7.0 * label.size();
  m.svg.line(x, 14, x + 20, 14, "stroke=\"" + person_colour + "\" stroke-width=\"3\"");
  m.svg.text(x + 25, 18, "people (a dot every " + svg_num(kTimeMark, 0) + " s)", "");
  return m.svg.str();
}

std::string doors_svg(const std::vector<Scenario>& scenarios, const EvalOptions& options,
                      const std::vector<DoorPoint>& points) {
  if (points.empty()) return "";
  std::vector<size_t> panels;
  double w_lo = points.front().width, w_hi = points.front().width;
  for (const DoorPoint& p : points) {
    if (std::find(panels.begin(), panels.end(), p.scenario) == panels.end())
      panels.push_back(p.scenario);
    w_lo = std::min(w_lo, p.width);
    w_hi = std::max(w_hi, p.width);
  }
  if (w_hi - w_lo < 1e-9) w_lo -= 0.05, w_hi += 0.05;
  const double pw = 340, ph = 260;                 // panel size (px)
  const double left = 48, top = 30, right = 12, bottom = 40;  // plot margins within a panel
  Svg svg(pw * panels.size(), ph + kLegendHeight);
  svg.rect(0, 0, svg.width(), svg.height(), R"(fill="#ffffff")");

  for (size_t k = 0; k < panels.size(); ++k) {
    const Scenario& sc = scenarios[panels[k]];
    const double x0 = k * pw;
    const PlotFrame f(w_lo, w_hi, 0, 100, x0 + left, kLegendHeight + top, pw - left - right,
                      ph - top - bottom, false);
    svg.text(x0 + pw / 2, kLegendHeight + 18, sc.name,
             R"(text-anchor="middle" font-weight="bold")");
    for (int pct = 0; pct <= 100; pct += 25) {
      svg.line(f.px(w_lo), f.py(pct), f.px(w_hi), f.py(pct), R"(stroke="#dddddd")");
      svg.text(f.px(w_lo) - 6, f.py(pct) + 4, std::to_string(pct), R"(text-anchor="end")");
    }
    for (double wd = std::ceil(w_lo * 10 - 1e-9) / 10; wd <= w_hi + 1e-9; wd += 0.1) {
      svg.line(f.px(wd), f.py(0), f.px(wd), f.py(0) + 4, R"(stroke="#000000")");
      svg.text(f.px(wd), f.py(0) + 16, svg_num(wd, 1), R"(text-anchor="middle")");
    }
    svg.line(f.px(w_lo), f.py(0), f.px(w_hi), f.py(0), R"(stroke="#000000")");
    svg.line(f.px(w_lo), f.py(0), f.px(w_lo), f.py(100), R"(stroke="#000000")");
    if (sc.nominal_width >= w_lo && sc.nominal_width <= w_hi)
      svg.line(f.px(sc.nominal_width), f.py(0), f.px(sc.nominal_width), f.py(100),
               R"(stroke="#888888" stroke-dasharray="4,3")");
    svg.text(x0 + left + (pw - left - right) / 2, ph + kLegendHeight - 6, "door width (m)",
             R"(text-anchor="middle")");
    svg.text(x0 + 12, kLegendHeight + top + (ph - top - bottom) / 2, "success (%)",
             "text-anchor=\"middle\" transform=\"rotate(-90 " + svg_num(x0 + 12) + " " +
                 svg_num(kLegendHeight + top + (ph - top - bottom) / 2) + ")\"");
    for (size_t c = 0; c < options.controllers.size(); ++c) {
      const std::string colour = series_colour(options.controllers[c], c);
      SvgPoints line;
      for (const DoorPoint& p : points)
        if (p.scenario == panels[k] && p.controller == c)
          line.push_back({f.px(p.width), f.py(100 * p.success_rate())});
      svg.polyline(line, "fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"2\"");
      for (const auto& [x, y] : line) svg.circle(x, y, 3, "fill=\"" + colour + "\"");
    }
  }
  double x = 8;
  for (size_t c = 0; c < options.controllers.size(); ++c) {
    const std::string& name = options.controllers[c];
    svg.line(x, 14, x + 20, 14, "stroke=\"" + series_colour(name, c) + "\" stroke-width=\"3\"");
    svg.text(x + 25, 18, name, "");
    x += 40 + 7.0 * name.size();
  }
  svg.line(x, 14, x + 20, 14, R"(stroke="#888888" stroke-dasharray="4,3")");
  svg.text(x + 25, 18, "door width of the world file", "");
  return svg.str();
}

}  // namespace cdds::eval
