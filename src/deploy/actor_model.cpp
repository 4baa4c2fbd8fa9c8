#include "cdds/deploy/actor_model.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <utility>

#include "cdds/core/one_line.hpp"
#include "cdds/deploy/observation.hpp"
#include "cdds/io/h5_checksum.hpp"
#include "cdds/io/h5_file.hpp"

namespace cdds::deploy {

namespace {

using RowMajorXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr double kTwoPi = 6.28318530717958647692;
const char* const kActivations[] = {"relu", "tanh", "sigmoid", "linear"};

[[noreturn]] void bad(const std::string& source, const std::string& item, const std::string& what) {
  throw InputError(one_line(source + ": " + item + ": " + what));  // items may hold any byte
}

std::string layer_name(size_t i) { return "actor/layer" + std::to_string(i); }

std::string shape_text(const std::vector<size_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < parts.size(); ++i) s += (i ? sep : "") + parts[i];
  return s;
}

std::vector<std::string> split_activations(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t a = item.find_first_not_of(" \t");
    const size_t b = item.find_last_not_of(" \t");
    out.push_back(a == std::string::npos ? "" : item.substr(a, b - a + 1));
  }
  return out;
}

bool known_activation(const std::string& name) {
  for (const char* a : kActivations) {
    if (name == a) return true;
  }
  return false;
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void validate_meta(const PolicyMeta& m, const std::string& source) {
  if (m.lidar_beams < 1) bad(source, "meta/lidar_beams", "must be >= 1, got " + number(m.lidar_beams));
  if (m.lidar_bins < 1 || m.lidar_bins > m.lidar_beams) {
    bad(source, "meta/lidar_bins",
        "must be in [1, lidar_beams = " + std::to_string(m.lidar_beams) + "], got " +
            std::to_string(m.lidar_bins));
  }
  if (!(m.lidar_fov > 0 && m.lidar_fov <= kTwoPi)) {
    bad(source, "meta/lidar_fov", "must be in (0, 2 pi] rad, got " + number(m.lidar_fov));
  }
  if (!(m.lidar_range_min >= 0 && std::isfinite(m.lidar_range_min))) {
    bad(source, "meta/lidar_range_min", "must be finite and >= 0 m, got " + number(m.lidar_range_min));
  }
  if (!(m.lidar_range_max > m.lidar_range_min && std::isfinite(m.lidar_range_max))) {
    bad(source, "meta/lidar_range_max",
        "must be finite and > lidar_range_min = " + number(m.lidar_range_min) + " m, got " +
            number(m.lidar_range_max));
  }
  if (!(m.v_max > 0 && std::isfinite(m.v_max))) {
    bad(source, "meta/v_max", "must be finite and > 0 m/s, got " + number(m.v_max));
  }
  if (!(m.omega_max > 0 && std::isfinite(m.omega_max))) {
    bad(source, "meta/omega_max", "must be finite and > 0 rad/s, got " + number(m.omega_max));
  }
  if (!(m.control_period > 0 && std::isfinite(m.control_period))) {
    bad(source, "meta/control_period", "must be finite and > 0 s, got " + number(m.control_period));
  }
  if (!(m.output_filter_alpha >= 0 && m.output_filter_alpha < 1)) {
    bad(source, "meta/output_filter_alpha",
        "must be in [0, 1) (0 = off), got " + number(m.output_filter_alpha));
  }
  if (!(m.output_filter_fade_range >= 0 && std::isfinite(m.output_filter_fade_range))) {
    bad(source, "meta/output_filter_fade_range",
        "must be finite and >= 0 m (0 = no fade), got " + number(m.output_filter_fade_range));
  }
  if (!(m.arbitration_free_range >= 0 && std::isfinite(m.arbitration_free_range))) {
    bad(source, "meta/arbitration_free_range",
        "must be finite and >= 0 m (0 = off), got " + number(m.arbitration_free_range));
  }
  if (m.arbitration_free_range > 0 &&
      !(m.arbitration_full_range >= 0 && m.arbitration_full_range < m.arbitration_free_range)) {
    bad(source, "meta/arbitration_full_range",
        "must be in [0, arbitration_free_range = " + number(m.arbitration_free_range) +
            ") m, got " + number(m.arbitration_full_range));
  }
  const GuardSpec& g = m.guard;
  if (!(g.horizon >= 0 && g.horizon <= 10)) {
    bad(source, "meta/guard_horizon", "must be in [0, 10] s (0 = off), got " + number(g.horizon));
  }
  if (!(g.margin >= 0 && g.margin <= 1)) {
    bad(source, "meta/guard_margin", "must be in [0, 1] m, got " + number(g.margin));
  }
  if (!(g.memory >= 0 && g.memory <= 20)) {
    bad(source, "meta/guard_memory", "must be in [0, 20] m, got " + number(g.memory));
  }
  if (!(g.backup_after >= 0 && g.backup_after <= 10)) {
    bad(source, "meta/guard_backup_after",
        "must be in [0, 10] s (0 = never), got " + number(g.backup_after));
  }
  if (!(g.backup_distance >= 0 && g.backup_distance <= 2)) {
    bad(source, "meta/guard_backup_distance", "must be in [0, 2] m, got " + number(g.backup_distance));
  }
  if (!(g.backup_speed > 0 && g.backup_speed <= m.v_max)) {
    bad(source, "meta/guard_backup_speed",
        "must be in (0, v_max = " + number(m.v_max) + "] m/s, got " + number(g.backup_speed));
  }
  if (!(g.start_free >= 0 && g.start_free <= 2)) {
    bad(source, "meta/guard_start_free", "must be in [0, 2] m, got " + number(g.start_free));
  }
  if (!(g.scan_latency >= 0 && g.scan_latency <= kMaxScanLatency)) {
    bad(source, "meta/guard_scan_latency",
        "must be in [0, " + std::to_string(kMaxScanLatency) + "] control periods, got " +
            std::to_string(g.scan_latency));
  }
  if (!(g.odometry_tolerance >= 0 && g.odometry_tolerance <= 0.5)) {
    bad(source, "meta/guard_odometry_tolerance",
        "must be in [0, 0.5], got " + number(g.odometry_tolerance));
  }
  const ChairModel& ch = m.chair;
  const std::pair<const char*, double> positive[] = {
      {"meta/chair_length", ch.length},        {"meta/chair_width", ch.width},
      {"meta/wheel_radius", ch.wheel_radius},  {"meta/wheel_half_track", ch.half_track},
      {"meta/wheel_accel_max", ch.wheel_accel_max},
      {"meta/wheel_speed_max", ch.wheel_speed_max}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0 && value < 1000)) {
      bad(source, name, "must be in (0, 1000), got " + number(value));
    }
  }
  if (!(ch.motor_steps >= 1 && ch.motor_steps <= 1000)) {
    bad(source, "meta/motor_steps", "must be in [1, 1000], got " + std::to_string(ch.motor_steps));
  }
  if (!(ch.motor_tau >= 0 && ch.motor_tau < 100)) {
    bad(source, "meta/motor_tau", "must be in [0, 100) s, got " + number(ch.motor_tau));
  }
  if (!(std::abs(ch.lidar_x) < 100 && std::abs(ch.lidar_y) < 100)) {
    bad(source, "meta/lidar_mount_x", "the mount must be finite and within 100 m of O, got (" +
                                          number(ch.lidar_x) + ", " + number(ch.lidar_y) + ")");
  }
  const std::string history = history_error(m.obs_history);
  if (!history.empty()) bad(source, "meta/obs_history", history);
  const std::string layout = observation_layout(m.lidar_bins, m.obs_history);
  if (!m.obs_layout.empty() && m.obs_layout != layout) {
    bad(source, "meta/obs_layout",
        "expected \"" + layout + "\" (this library builds no other), got \"" + m.obs_layout + "\"");
  }
}

// The guard's and the chair's float64 items of the meta (all optional), by dataset name; for
// a const or a mutable meta.
template <class Meta>
auto guard_items(Meta& m) {
  using Ptr = decltype(&m.guard.horizon);
  return std::array<std::pair<const char*, Ptr>, 16>{{
      {"meta/guard_horizon", &m.guard.horizon},
      {"meta/guard_margin", &m.guard.margin},
      {"meta/guard_memory", &m.guard.memory},
      {"meta/guard_backup_after", &m.guard.backup_after},
      {"meta/guard_backup_distance", &m.guard.backup_distance},
      {"meta/guard_backup_speed", &m.guard.backup_speed},
      {"meta/guard_start_free", &m.guard.start_free},
      {"meta/chair_length", &m.chair.length},
      {"meta/chair_width", &m.chair.width},
      {"meta/lidar_mount_x", &m.chair.lidar_x},
      {"meta/lidar_mount_y", &m.chair.lidar_y},
      {"meta/motor_tau", &m.chair.motor_tau},
      {"meta/wheel_radius", &m.chair.wheel_radius},
      {"meta/wheel_half_track", &m.chair.half_track},
      {"meta/wheel_accel_max", &m.chair.wheel_accel_max},
      {"meta/wheel_speed_max", &m.chair.wheel_speed_max},
  }};
}

// A count stored as an int64 scalar, in [1, 2^20].
int read_count(const io::H5File& f, const std::string& name) {
  const int64_t v = f.read_int64(name);
  if (v < 1 || v > (int64_t{1} << 20)) {
    bad(f.path(), name, "must be in [1, 1048576], got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

// Every entry of `a` finite and within kMaxAbsWeight; else the first bad one, by index.
void check_weights(const Eigen::MatrixXf& a, const std::string& source, const std::string& item) {
  if (a.allFinite() && (a.size() == 0 || a.cwiseAbs().maxCoeff() <= kMaxAbsWeight)) return;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const float v = a(r, c);
      if (std::isfinite(v) && std::abs(v) <= kMaxAbsWeight) continue;
      std::ostringstream value;  // a float's digits, not its double's
      value.precision(7);
      value << v;
      const std::string at = a.cols() == 1 ? "[" + std::to_string(r) + "]"
                                           : "[" + std::to_string(r) + ", " + std::to_string(c) + "]";
      bad(source, item,
          (std::isfinite(v) ? "holds " + value.str() + " at " + at + ", beyond |w| <= " +
                                  number(kMaxAbsWeight) + " (a corrupt or edited file?)"
                            : "holds non-finite values: " + value.str() + " at " + at));
    }
  }
}

}  // namespace

std::vector<int> layer_sizes(const ActorModel& model) {
  std::vector<int> sizes;
  if (model.W.empty()) return sizes;
  sizes.push_back(static_cast<int>(model.W[0].cols()));
  for (const auto& w : model.W) sizes.push_back(static_cast<int>(w.rows()));
  return sizes;
}

ActorModel make_zero_actor(const std::vector<int>& sizes,
                           const std::vector<std::string>& activations, const PolicyMeta& meta) {
  if (sizes.size() < 2 || activations.size() != sizes.size() - 1) {
    throw InputError("actor: " + std::to_string(sizes.size()) + " layer sizes need " +
                     std::to_string(sizes.size() < 2 ? 1 : sizes.size() - 1) +
                     " activations, got " + std::to_string(activations.size()));
  }
  ActorModel m;
  for (size_t i = 0; i + 1 < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i + 1] < 1) throw InputError("actor: layer sizes must be >= 1");
    m.W.push_back(Eigen::MatrixXf::Zero(sizes[i + 1], sizes[i]));
    m.b.push_back(Eigen::VectorXf::Zero(sizes[i + 1]));
  }
  m.activations = activations;
  m.meta = meta;
  return m;
}

void validate_actor(const ActorModel& model, const std::string& source) {
  validate_meta(model.meta, source);
  const size_t n = model.W.size();
  if (n == 0) bad(source, "actor", "no layers");
  if (model.b.size() != n) {
    bad(source, "actor", std::to_string(n) + " weight matrices but " +
                             std::to_string(model.b.size()) + " bias vectors");
  }
  if (model.activations.size() != n) {
    bad(source, "actor/activations",
        "expected " + std::to_string(n) + " entries (one per layer), got " +
            std::to_string(model.activations.size()) + " (\"" + join(model.activations, ",") +
            "\")");
  }
  const Eigen::Index inputs = obs_dim(model.meta);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::MatrixXf& w = model.W[i];
    const Eigen::Index expected_in = i == 0 ? inputs : model.W[i - 1].rows();
    if (w.rows() < 1 || w.cols() != expected_in) {
      const std::string why = i == 0 ? " inputs (lidar_bins + 4 + lidar_bins per history lag)"
                                     : " inputs (the outputs of layer" + std::to_string(i - 1) + ")";
      bad(source, layer_name(i) + "/W",
          "expected shape [out, " + std::to_string(expected_in) + "]: " +
              std::to_string(expected_in) + why + ", found [" + std::to_string(w.rows()) + ", " +
              std::to_string(w.cols()) + "]");
    }
    if (model.b[i].size() != w.rows()) {
      bad(source, layer_name(i) + "/b",
          "expected " + std::to_string(w.rows()) + " entries (rows of W), found " +
              std::to_string(model.b[i].size()));
    }
    check_weights(w, source, layer_name(i) + "/W");
    check_weights(model.b[i], source, layer_name(i) + "/b");
    if (!known_activation(model.activations[i])) {
      bad(source, "actor/activations",
          "unknown activation \"" + model.activations[i] + "\" for layer" + std::to_string(i) +
              " (expected relu, tanh, sigmoid or linear)");
    }
  }
  if (model.W.back().rows() != 2) {
    bad(source, layer_name(n - 1) + "/W",
        "the last layer must have 2 outputs (a1, a2), found " +
            std::to_string(model.W.back().rows()));
  }
}

void save_actor(const std::string& path, const ActorModel& model) {
  validate_actor(model, path);
  io::AtomicH5Writer writer(path);
  io::H5File& f = writer.file();
  for (size_t i = 0; i < model.W.size(); ++i) {
    const RowMajorXf w = model.W[i];
    f.write(layer_name(i) + "/W", w.data(),
            {static_cast<size_t>(w.rows()), static_cast<size_t>(w.cols())});
    f.write(layer_name(i) + "/b", model.b[i].data(), {static_cast<size_t>(model.b[i].size())});
  }
  f.write_string("actor/activations", join(model.activations, ","));
  const PolicyMeta& m = model.meta;
  f.write_string("meta/obs_layout", m.obs_layout.empty()
                                        ? observation_layout(m.lidar_bins, m.obs_history)
                                        : m.obs_layout);
  if (!m.obs_history.empty()) {
    const std::vector<int64_t> lags(m.obs_history.begin(), m.obs_history.end());
    f.write("meta/obs_history", lags.data(), {lags.size()});
  }
  f.write_string("meta/action_mapping", action_mapping_text(m.action_mode));
  const int64_t beams = m.lidar_beams;
  const int64_t bins = m.lidar_bins;
  f.write("meta/lidar_beams", &beams, {});
  f.write("meta/lidar_bins", &bins, {});
  f.write("meta/lidar_fov", &m.lidar_fov, {});
  f.write("meta/lidar_range_min", &m.lidar_range_min, {});
  f.write("meta/lidar_range_max", &m.lidar_range_max, {});
  f.write("meta/v_max", &m.v_max, {});
  f.write("meta/omega_max", &m.omega_max, {});
  f.write("meta/control_period", &m.control_period, {});
  f.write("meta/output_filter_alpha", &m.output_filter_alpha, {});
  f.write("meta/output_filter_fade_range", &m.output_filter_fade_range, {});
  f.write("meta/arbitration_full_range", &m.arbitration_full_range, {});
  f.write("meta/arbitration_free_range", &m.arbitration_free_range, {});
  for (const auto& [name, value] : guard_items(m)) f.write(name, value, {});
  const int64_t motor_steps = m.chair.motor_steps;
  f.write("meta/motor_steps", &motor_steps, {});
  const int64_t seen_only = m.guard.seen_only ? 1 : 0;
  f.write("meta/guard_seen_only", &seen_only, {});
  if (m.guard.scan_latency != 0) {  // written only when set: older readers' files stay the same
    const int64_t latency = m.guard.scan_latency;
    f.write("meta/guard_scan_latency", &latency, {});
  }
  if (m.guard.odometry_tolerance != 0)  // likewise
    f.write("meta/guard_odometry_tolerance", &m.guard.odometry_tolerance, {});
  f.write_string("meta/config_hash", m.config_hash);
  f.write_string("meta/git_revision", m.git_revision);
  f.set_attribute("", "format", kActorFormat);
  f.set_attribute("", "format_version", int64_t{kActorFormatVersion});
  io::write_checksums(f);
  writer.commit();
}

ActorModel load_actor(const std::string& path, const LoadOptions& options) {
  const io::H5File f = io::H5File::open_read(
      path, options.require_digest ? io::DigestRule::kRequire : io::DigestRule::kAllowAbsent);
  if (!f.file_digest().present) {
    io::warn_once(path + ": no file digest (written before cdds wrote them), read by HDF5 "
                  "unverified; re-export it once: cdds export --actor " + path + " --out NEW.h5");
  }
  if (!f.has_attribute("", "format")) {
    bad(path, "/@format", "missing: not a cdds actor file (expected \"" +
                              std::string(kActorFormat) + "\")");
  }
  const std::string format = f.attribute("", "format");
  if (format != kActorFormat) {
    bad(path, "/@format", "expected \"" + std::string(kActorFormat) + "\", got \"" + format + "\"");
  }
  const int64_t version = f.attribute_int("", "format_version");
  if (version != kActorFormatVersion) {
    bad(path, "/@format_version",
        "unsupported version " + std::to_string(version) + " (this library reads " +
            std::to_string(kActorFormatVersion) + ")");
  }
  // Every dataset against its checksum before any is used.
  const io::ChecksumCheck check = io::verify_checksums(f);
  if (!check.present) {
    io::warn_once(path + ": no content checksum (written before cdds checked them), loaded "
                  "unverified; re-export it once: cdds export --actor " + path + " --out NEW.h5");
  }

  // Layers are actor/layer0 .. actor/layer<L-1>, without gaps.
  if (!f.has("actor")) bad(path, "actor", "missing group");
  std::map<size_t, std::string> layers;
  for (const std::string& child : f.children("actor")) {
    if (child == "activations") continue;
    const std::string digits = child.rfind("layer", 0) == 0 ? child.substr(5) : "";
    if (digits.empty() || digits.size() > 6 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      bad(path, "actor/" + child, "unexpected entry (expected layer<i> and activations)");
    }
    layers[std::stoul(digits)] = child;
  }
  if (layers.empty()) bad(path, "actor", "no layers (expected actor/layer0/W, ...)");
  for (size_t i = 0; i < layers.size(); ++i) {
    if (layers.count(i) == 0) bad(path, layer_name(i), "missing layer");
  }

  ActorModel model;
  for (size_t i = 0; i < layers.size(); ++i) {
    const std::string w_name = layer_name(i) + "/W";
    const std::string b_name = layer_name(i) + "/b";
    const std::vector<size_t> ws = f.shape(w_name);
    if (ws.size() != 2) bad(path, w_name, "expected a 2-D array [out, in], found " + shape_text(ws));
    const std::vector<size_t> bs = f.shape(b_name);
    if (bs.size() != 1) bad(path, b_name, "expected a 1-D array [out], found " + shape_text(bs));
    RowMajorXf w(static_cast<Eigen::Index>(ws[0]), static_cast<Eigen::Index>(ws[1]));
    f.read(w_name, w.data(), ws[0] * ws[1]);
    Eigen::VectorXf b(static_cast<Eigen::Index>(bs[0]));
    f.read(b_name, b.data(), bs[0]);
    model.W.emplace_back(w);
    model.b.push_back(std::move(b));
  }
  model.activations = split_activations(f.read_string("actor/activations"));

  PolicyMeta& m = model.meta;
  m.obs_layout = f.read_string("meta/obs_layout");
  const std::string mapping = f.read_string("meta/action_mapping");
  if (mapping == kActionMapping) {
    m.action_mode = ActionMode::kAbsolute;
  } else if (mapping == kResidualActionMapping) {
    m.action_mode = ActionMode::kResidual;
  } else {
    bad(path, "meta/action_mapping",
        "expected \"" + std::string(kActionMapping) + "\" or \"" +
            std::string(kResidualActionMapping) + "\", got \"" + mapping + "\"");
  }
  m.lidar_beams = read_count(f, "meta/lidar_beams");
  m.lidar_bins = read_count(f, "meta/lidar_bins");
  if (f.has("meta/obs_history")) {
    for (int64_t lag : f.read_int64s("meta/obs_history")) {
      if (lag < 1 || lag > kMaxHistoryLag)
        bad(path, "meta/obs_history", "lags must be in [1, " + std::to_string(kMaxHistoryLag) +
                                          "] control steps, got " + std::to_string(lag));
      m.obs_history.push_back(static_cast<int>(lag));
    }
  }
  m.lidar_fov = f.read_double("meta/lidar_fov");
  m.lidar_range_min = f.read_double("meta/lidar_range_min");
  m.lidar_range_max = f.read_double("meta/lidar_range_max");
  m.v_max = f.read_double("meta/v_max");
  m.omega_max = f.read_double("meta/omega_max");
  // Optional in format version 1: defaults when absent.
  if (f.has("meta/control_period")) m.control_period = f.read_double("meta/control_period");
  if (f.has("meta/output_filter_alpha")) {
    m.output_filter_alpha = f.read_double("meta/output_filter_alpha");
  }
  if (f.has("meta/output_filter_fade_range")) {
    m.output_filter_fade_range = f.read_double("meta/output_filter_fade_range");
  }
  if (f.has("meta/arbitration_free_range")) {
    m.arbitration_free_range = f.read_double("meta/arbitration_free_range");
  }
  if (f.has("meta/arbitration_full_range")) {
    m.arbitration_full_range = f.read_double("meta/arbitration_full_range");
  }
  for (const auto& [name, value] : guard_items(m)) {
    if (f.has(name)) *value = f.read_double(name);
  }
  if (f.has("meta/motor_steps")) m.chair.motor_steps = read_count(f, "meta/motor_steps");
  if (f.has("meta/guard_seen_only")) {
    const int64_t seen_only = f.read_int64("meta/guard_seen_only");
    if (seen_only != 0 && seen_only != 1)
      bad(path, "meta/guard_seen_only", "must be 0 or 1, got " + std::to_string(seen_only));
    m.guard.seen_only = seen_only == 1;
  }
  if (f.has("meta/guard_scan_latency")) {
    const int64_t latency = f.read_int64("meta/guard_scan_latency");
    if (latency < 0 || latency > kMaxScanLatency)
      bad(path, "meta/guard_scan_latency",
          "must be in [0, " + std::to_string(kMaxScanLatency) + "], got " +
              std::to_string(latency));
    m.guard.scan_latency = static_cast<int>(latency);
  }
  if (f.has("meta/guard_odometry_tolerance"))
    m.guard.odometry_tolerance = f.read_double("meta/guard_odometry_tolerance");
  m.config_hash = f.read_string("meta/config_hash");
  m.git_revision = f.read_string("meta/git_revision");
  if (m.obs_layout.empty()) bad(path, "meta/obs_layout", "is empty");
  validate_actor(model, path);
  model.content_sha256 = check.content_sha256;
  model.file_sha256 = f.file_digest().sha256;
  return model;
}

}  // namespace cdds::deploy
