// cdds export: the actor of a run in the deployment format (docs/formats.md).
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cdds/train/export.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// "FULL:FREE" in metres with 0 <= FULL < FREE, or "off".
std::pair<double, double> parse_arbitration(const std::string& text) {
  if (text == "off") return {0.0, 0.0};
  const std::string what = "--arbitration: expected FULL:FREE in m with 0 <= FULL < FREE, or off; got \"" + text + "\"";
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw InputError(what);
  try {
    size_t n1 = 0, n2 = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    const double full = std::stod(a, &n1), free = std::stod(b, &n2);
    if (n1 != a.size() || n2 != b.size() || !(full >= 0 && full < free && std::isfinite(free)))
      throw InputError(what);
    return {full, free};
  } catch (const std::logic_error&) {
    throw InputError(what);
  }
}

}  // namespace

void register_export(CLI::App& app) {
  struct Options {
    std::string run, out, which = "best";
    std::optional<double> output_filter;
    std::string arbitration;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Export a run's actor for deployment (actor.h5)");
  cmd->add_option("--run", opt->run, "Run directory")->required();
  cmd->add_option("--out", opt->out, "Output file")->required();
  cmd->add_option("--which", opt->which, "best (best evaluation return) or latest (checkpoint)")
      ->capture_default_str();
  cmd->add_option("--output-filter", opt->output_filter,
                  "Output low-pass alpha in [0, 1) for the exported actor, instead of the "
                  "training's env.output_filter (0 = off)");
  cmd->add_option("--arbitration", opt->arbitration,
                  "FULL:FREE (m) or off: the authority arbitration of the exported actor, instead "
                  "of the training's env.arbitration");
  cmd->callback([opt] {
    train::DeployOverrides o;
    if (opt->output_filter) {
      const double a = *opt->output_filter;
      if (!(a >= 0 && a < 1))
        throw InputError("--output-filter: must be in [0, 1), got " + format_number(a));
      o.output_filter = a;
    }
    if (!opt->arbitration.empty()) o.arbitration = parse_arbitration(opt->arbitration);
    train::export_run(opt->run, opt->out, opt->which, CDDS_GIT_REVISION, o);
    std::printf("wrote %s (%s actor of %s)\n", opt->out.c_str(), opt->which.c_str(), opt->run.c_str());
  });
}

}  // namespace cdds::cli
