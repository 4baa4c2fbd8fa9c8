#include "cdds/eval/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cdds/core/error.hpp"
#include "cdds/io/yaml_reader.hpp"

namespace cdds::eval {

namespace {

bool is_eval_override(const std::string& s) { return s.rfind("eval.", 0) == 0; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string width_override(double width) {
  std::ostringstream s;
  s.precision(10);
  s << "doors.0.width=" << width;
  return s.str();
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const DriverConfig& driver_base) {
  Scenario s;
  s.file = path;
  const std::string text = read_text(path);
  s.world_text = text;  // the world parser skips the `eval:` section
  std::vector<std::string> eval_overrides;
  for (const std::string& o : overrides)
    (is_eval_override(o) ? eval_overrides : s.world_overrides).push_back(o);

  sim::WorldSpec world = sim::parse_world(s.world_text, path, s.world_overrides);
  world.file = path;
  s.name = world.name;
  if (world.route.size() < 2)
    throw InputError(path + ": route: the evaluation needs a route of at least two waypoints");
  if (world.goal.kind == sim::GoalSpec::Kind::kNone)
    throw InputError(path + ": goal: the evaluation needs a goal region");
  for (size_t i = 0; i < world.doors.size(); ++i)
    if (world.doors[i].random_width())
      throw InputError(path + ": doors." + std::to_string(i) +
                       ".width: the evaluation needs a fixed door width (it reports results "
                       "per width), not a range");

  io::YamlDoc doc = io::YamlDoc::from_string(text, path);
  for (const std::string& o : eval_overrides) doc.apply_override(o);
  io::MapReader root(doc, doc.root(), "");
  io::MapReader ev = root.map("eval");
  s.time_limit = ev.get_in<double>("time_limit", 60.0, 0.1, 1e6);
  s.door_sweep = ev.get<bool>("door_sweep", !world.doors.empty());
  if (s.door_sweep && world.doors.empty())
    ev.fail("door_sweep", "the world has no door to sweep");
  io::MapReader dr = ev.map("driver");
  s.driver = read_driver_config(dr, driver_base);
  ev.finish();

  s.nominal_width = world.doors.empty() ? 0.0 : world.doors[0].width;
  s.world = std::make_shared<const sim::WorldSpec>(std::move(world));
  return s;
}

std::shared_ptr<const sim::WorldSpec> world_with_door_width(const Scenario& s, double width) {
  std::vector<std::string> overrides = s.world_overrides;
  overrides.push_back(width_override(width));
  sim::WorldSpec w = sim::parse_world(s.world_text, s.file, overrides);
  w.file = s.file;
  return std::make_shared<const sim::WorldSpec>(std::move(w));
}

std::vector<std::string> suite_files(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("--suite " + dir + ": not a directory");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError("--suite " + dir + ": no *.yaml world files");
  return files;
}

std::vector<double> parse_widths(const std::string& spec, const std::string& flag) {
  const std::string usage = flag + ": expected a:b:step (m), got \"" + spec + "\"";
  std::vector<std::string> parts;
  std::istringstream in(spec);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  if (parts.size() != 3) throw InputError(usage);
  double v[3];
  for (int i = 0; i < 3; ++i) {
    size_t used = 0;
    try {
      v[i] = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[i].size() || !std::isfinite(v[i])) throw InputError(usage);
  }
  if (v[0] <= 0 || v[1] < v[0] || v[2] <= 0)
    throw InputError(flag + ": need 0 < a <= b and step > 0, got \"" + spec + "\"");
  const int count = static_cast<int>(std::floor((v[1] - v[0]) / v[2] + 1e-6)) + 1;
  if (count > 1000) throw InputError(flag + ": more than 1000 widths in \"" + spec + "\"");
  std::vector<double> widths;
  for (int i = 0; i < count; ++i)
    widths.push_back(std::round((v[0] + i * v[2]) * 1e6) / 1e6);  // 0.71 + 2 * 0.05 = 0.81
  return widths;
}

}  // namespace cdds::eval
