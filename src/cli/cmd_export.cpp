// cdds export: the actor of a run in the deployment format (docs/formats.md).
#include <cmath>
#include <cstdio>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cdds/train/export.hpp"
#include "cdds/train/onnx_export.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

// A whole-string number, or nullopt.
std::optional<double> parse_number(const std::string& text) {
  try {
    size_t n = 0;
    const double v = std::stod(text, &n);
    if (n == text.size() && std::isfinite(v)) return v;
  } catch (const std::logic_error&) {
  }
  return std::nullopt;
}

// "A:B" as two numbers, or nullopt.
std::optional<std::pair<double, double>> parse_pair(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const auto a = parse_number(text.substr(0, colon)), b = parse_number(text.substr(colon + 1));
  if (!a || !b) return std::nullopt;
  return std::make_pair(*a, *b);
}

// "ALPHA" or "ALPHA:FADE" with 0 <= ALPHA < 1 and FADE >= 0 (m).
std::pair<double, double> parse_output_filter(const std::string& text) {
  std::optional<std::pair<double, double>> p = parse_pair(text);
  if (!p && text.find(':') == std::string::npos) {
    if (const auto a = parse_number(text)) p = std::make_pair(*a, 0.0);
  }
  if (!p || !(p->first >= 0 && p->first < 1 && p->second >= 0))
    throw InputError("--output-filter: expected ALPHA or ALPHA:FADE_RANGE with 0 <= ALPHA < 1 and "
                     "FADE_RANGE >= 0 m; got \"" + text + "\"");
  return *p;
}

// "FULL:FREE" in metres with 0 <= FULL < FREE, or "off".
std::pair<double, double> parse_arbitration(const std::string& text) {
  if (text == "off") return {0.0, 0.0};
  const auto p = parse_pair(text);
  if (!p || !(p->first >= 0 && p->first < p->second))
    throw InputError("--arbitration: expected FULL:FREE in m with 0 <= FULL < FREE, or off; got \"" +
                     text + "\"");
  return *p;
}

// "HORIZON:MARGIN[:MEMORY]" (s, m, m) within the guard's ranges, or "off".
deploy::GuardSpec parse_guard(const std::string& text) {
  deploy::GuardSpec g;
  if (text == "off") return g;
  const auto fail = [&] {
    return InputError("--guard: expected HORIZON:MARGIN[:MEMORY] with 0 < HORIZON <= 10 s, "
                      "0 <= MARGIN <= 1 m and 0 <= MEMORY <= 20 m, or off; got \"" + text + "\"");
  };
  std::optional<std::pair<double, double>> p;
  const size_t second = text.find(':', text.find(':') + 1);
  if (text.find(':') != std::string::npos && second != std::string::npos) {
    p = parse_pair(text.substr(0, second));
    const auto memory = parse_number(text.substr(second + 1));
    if (!memory) throw fail();
    g.memory = *memory;
  } else {
    p = parse_pair(text);
  }
  if (!p) throw fail();
  g.horizon = p->first;
  g.margin = p->second;
  if (!(g.horizon > 0 && g.horizon <= 10 && g.margin >= 0 && g.margin <= 1 && g.memory >= 0 &&
        g.memory <= 20))
    throw fail();
  return g;
}

// "AFTER:DISTANCE:SPEED" (s, m, m/s) within the back-up's ranges, or "off" (AFTER 0).
std::array<double, 3> parse_backup(const std::string& text) {
  if (text == "off") return {0.0, deploy::GuardSpec{}.backup_distance, deploy::GuardSpec{}.backup_speed};
  const size_t first = text.find(':');
  const size_t second = first == std::string::npos ? first : text.find(':', first + 1);
  std::optional<double> after, distance, speed;
  if (second != std::string::npos) {
    after = parse_number(text.substr(0, first));
    distance = parse_number(text.substr(first + 1, second - first - 1));
    speed = parse_number(text.substr(second + 1));
  }
  if (!after || !distance || !speed || !(*after > 0 && *after <= 10) ||
      !(*distance >= 0 && *distance <= 2) || !(*speed > 0 && *speed <= 10)) {
    throw InputError("--backup: expected AFTER:DISTANCE:SPEED with 0 < AFTER <= 10 s, "
                     "0 <= DISTANCE <= 2 m and 0 < SPEED <= 10 m/s, or off; got \"" + text + "\"");
  }
  return {*after, *distance, *speed};
}

// "START_FREE" (m, in [0, 2]) or "off".
std::pair<bool, double> parse_seen_only(const std::string& text) {
  if (text == "off") return {false, deploy::GuardSpec{}.start_free};
  const std::optional<double> start = parse_number(text);
  if (!start || !(*start >= 0 && *start <= 2))
    throw InputError("--seen-only: expected START_FREE with 0 <= START_FREE <= 2 m, or off; got \"" +
                     text + "\"");
  return {true, *start};
}

}  // namespace

void register_export(CLI::App& app) {
  struct Options {
    std::string run, actor, out, onnx, which = "best";
    std::string output_filter, arbitration, guard, backup, seen_only;
    int scan_latency = -1;
    double odometry_tolerance = -1;
    int last = 5;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Export a run's actor for deployment (actor.h5), or re-export an actor.h5 with "
                "other deployment settings; --onnx writes it as an ONNX model as well or instead");
  CLI::Option* run = cmd->add_option("--run", opt->run, "Run directory");
  CLI::Option* actor = cmd->add_option(
      "--actor", opt->actor,
      "An exported actor.h5 instead of a run: written again with the deployment settings "
      "given (--output-filter, --arbitration, --guard, --backup, --seen-only), its weights "
      "unchanged");
  run->excludes(actor);
  actor->excludes(run);
  CLI::Option* out = cmd->add_option("--out", opt->out, "Output file (actor.h5)");
  CLI::Option* onnx = cmd->add_option(
      "--onnx", opt->onnx,
      "Also (or, without --out, only) write the actor as an ONNX model: observation in, v_ref "
      "and omega_ref out, the action mapping in the graph; not the output filter, the "
      "arbitration nor the guard (docs/formats.md, \"ONNX\")");
  cmd->add_option("--which", opt->which,
                  "best (best evaluation return), latest (checkpoint), selected "
                  "(selected_actor.h5, written by tools/select_actor.sh) or average (the mean "
                  "weights of the last --last snapshots)")
      ->capture_default_str();
  CLI::Option* last = cmd->add_option(
      "--last", opt->last, "With --which average: how many of the run's last snapshots to average");
  last->capture_default_str();
  cmd->add_option("--output-filter", opt->output_filter,
                  "ALPHA[:FADE_RANGE]: the output low-pass filter of the exported actor (alpha in "
                  "[0, 1), 0 = off; fading out below FADE_RANGE m), instead of the training's "
                  "env.output_filter and env.output_filter_fade_range");
  cmd->add_option("--arbitration", opt->arbitration,
                  "FULL:FREE (m) or off: the authority arbitration of the exported actor, instead "
                  "of the training's env.arbitration");
  cmd->add_option("--guard", opt->guard,
                  "HORIZON:MARGIN[:MEMORY] (s, m, m) or off: the footprint guard of the exported "
                  "actor (docs/formats.md, \"Footprint guard\"), instead of the config's "
                  "deploy.guard (with no back-up unless --backup, and not seen-only unless "
                  "--seen-only)");
  cmd->add_option("--backup", opt->backup,
                  "AFTER:DISTANCE:SPEED (s, m, m/s) or off: the guard backs the chair up DISTANCE at "
                  "SPEED, steered by the user, once it has stood AFTER seconds while the user "
                  "pushes forward (docs/formats.md, \"Footprint guard\")");
  cmd->add_option("--seen-only", opt->seen_only,
                  "START_FREE (m) or off: the guard lets no command take the footprint where the "
                  "chair has not been nor the LiDAR seen through, taking START_FREE m around "
                  "where a run starts as free (docs/formats.md, \"Footprint guard\")");
  CLI::Option* latency = cmd->add_option(
      "--scan-latency", opt->scan_latency,
      "K (control periods, 0-10): the LiDAR's scans reach the guard K periods late; it places "
      "their returns where the chair was then (docs/formats.md, \"Footprint guard\")");
  CLI::Option* tolerance = cmd->add_option(
      "--odometry-tolerance", opt->odometry_tolerance,
      "E (0-0.5): the odometry's speeds may be off by this share of the true ones; the guard "
      "keeps remembered points clear with the region such errors may have moved them over "
      "(docs/formats.md, \"Odometry tolerance\")");
  cmd->callback([opt, run, actor, last, cmd, latency, tolerance, out, onnx] {
    if (run->count() == 0 && actor->count() == 0)
      throw InputError("export: give --run DIR or --actor FILE");
    if (out->count() == 0 && onnx->count() == 0)
      throw InputError("export: give --out FILE.h5, --onnx FILE.onnx or both");
    if (out->count() > 0 && onnx->count() > 0 && opt->out == opt->onnx)
      throw InputError("--onnx: " + opt->onnx + " is the --out file too; give two files");
    if (out->count() == 0) {
      // An ONNX graph holds none of the deployment settings: changing them needs an actor.h5.
      for (const char* name : {"--output-filter", "--arbitration", "--guard", "--backup",
                               "--seen-only", "--scan-latency"}) {
        if (cmd->get_option(name)->count() > 0)
          throw InputError(std::string(name) + ": sets a deployment setting of the actor.h5, "
                           "which the ONNX graph does not hold; give --out FILE.h5 as well");
      }
    }
    const bool which_given = cmd->get_option("--which")->count() > 0;
    if (actor->count() > 0 && which_given)
      throw InputError("--which: applies to --run only (an --actor file is one actor)");
    if (last->count() > 0 && opt->which != "average")
      throw InputError("--last: applies to --which average only");
    train::DeployConfig o;
    if (!opt->output_filter.empty()) {
      const std::pair<double, double> f = parse_output_filter(opt->output_filter);
      o.output_filter = f.first;
      o.output_filter_fade_range = f.second;
    }
    if (!opt->arbitration.empty()) o.arbitration = parse_arbitration(opt->arbitration);
    if (!opt->guard.empty()) o.guard = parse_guard(opt->guard);
    if (!opt->backup.empty()) o.backup = parse_backup(opt->backup);
    if (!opt->seen_only.empty()) o.seen_only = parse_seen_only(opt->seen_only);
    if (latency->count() > 0) {
      if (opt->scan_latency < 0 || opt->scan_latency > deploy::kMaxScanLatency)
        throw InputError("--scan-latency: expected 0 to " +
                         std::to_string(deploy::kMaxScanLatency) + " control periods, got " +
                         std::to_string(opt->scan_latency));
      o.scan_latency = opt->scan_latency;
    }
    if (tolerance->count() > 0) {
      if (!(opt->odometry_tolerance >= 0 && opt->odometry_tolerance <= 0.5))
        throw InputError("--odometry-tolerance: expected 0 to 0.5, got " +
                         std::to_string(opt->odometry_tolerance));
      o.odometry_tolerance = opt->odometry_tolerance;
    }
    const std::string source = actor->count() > 0 ? opt->actor : opt->run;
    deploy::ActorModel model = actor->count() > 0
                                   ? train::reexported_actor(opt->actor, o)
                                   : train::run_actor(opt->run, opt->which, git_revision(), o,
                                                      opt->last);
    const std::string what =
        actor->count() > 0        ? "the actor of " + opt->actor
        : opt->which == "average" ? "the mean of the last " + std::to_string(opt->last) +
                                        " snapshots of " + opt->run
                                  : opt->which + " actor of " + opt->run;
    if (out->count() > 0) {
      deploy::save_actor(opt->out, model);
      model.content_sha256 = deploy::load_actor(opt->out).content_sha256;  // the ONNX names it
      std::printf("wrote %s (%s)\n", opt->out.c_str(), what.c_str());
    } else if (model.content_sha256.empty()) {
      throw InputError(actor->count() > 0
                           ? "--actor " + opt->actor + ": has no content checksum for the ONNX "
                             "file to name (written before checksums); give --out FILE.h5 as well"
                           : "--onnx: " + what + " is in no actor.h5 yet, so the ONNX file "
                             "would name no content_sha256; give --out FILE.h5 as well");
    }
    if (onnx->count() > 0) {
      const size_t bytes = train::write_onnx(opt->onnx, model, git_revision(), source);
      std::printf("wrote %s (%s as ONNX, %zu bytes; without the output filter, arbitration "
                  "and guard)\n",
                  opt->onnx.c_str(), what.c_str(), bytes);
    }
  });
}

}  // namespace cdds::cli
