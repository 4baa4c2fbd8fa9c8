#include "cdds/eval/faults.hpp"

#include <sstream>

#include "cdds/core/error.hpp"
#include "cdds/io/yaml_reader.hpp"

namespace cdds::eval {

EvalFaults load_faults(const std::string& path, const std::vector<std::string>& overrides) {
  io::YamlDoc doc = path.empty() ? io::YamlDoc::from_string("{}", "--set")
                                 : io::YamlDoc::load_file(path);
  for (const std::string& o : overrides) doc.apply_override(o);
  io::MapReader root(doc, doc.root(), "");
  io::MapReader f = root.map("faults");
  EvalFaults out;
  out.sensors = sim::parse_faults(f);
  io::MapReader u = f.map("user");
  out.user = read_user_faults(u);
  f.finish();
  root.finish();
  if (!path.empty() || !overrides.empty()) out.yaml = doc.dump();
  return out;
}

std::string describe_faults(const EvalFaults& f) {
  std::ostringstream s;
  auto add = [&s](const char* key, double value, double off) {
    if (value != off) s << (s.tellp() > 0 ? " " : "") << key << "=" << value;
  };
  const sim::LidarFaults& l = f.sensors.lidar;
  add("lidar.dropout", l.dropout, 0);
  add("lidar.burst_share", l.burst_share, 0);
  if (l.burst_share > 0) add("lidar.burst_beams", l.burst_beams, 0);
  add("lidar.incidence_max", l.incidence_max, 0);
  add("lidar.glass_boxes", l.glass_boxes, 0);
  add("lidar.glass_return", l.glass_return, 0);
  add("lidar.spurious", l.spurious, 0);
  add("lidar.latency", l.latency, 0);
  add("lidar.scan_drop", l.scan_drop, 0);
  if (l.stamp_on_arrival) s << (s.tellp() > 0 ? " " : "") << "lidar.stamp=arrival";
  const sim::OdometryFaults& o = f.sensors.odometry;
  add("odometry.scale_v", o.scale_v, 0);
  add("odometry.scale_omega", o.scale_omega, 0);
  add("odometry.bias_v", o.bias_v, 0);
  add("odometry.bias_omega", o.bias_omega, 0);
  add("odometry.slip", o.slip, 0);
  if (o.slip > 0) add("odometry.slip_error", o.slip_error, 0);
  const UserFaults& u = f.user;
  if (u.tremor_hz > 0) {
    add("user.tremor_hz", u.tremor_hz, 0);
    add("user.tremor_amplitude_v", u.tremor_amplitude_v, 0);
    add("user.tremor_amplitude_omega", u.tremor_amplitude_omega, 0);
  }
  add("user.let_go_rate", u.let_go_rate, 0);
  if (u.let_go_rate > 0) add("user.let_go_duration", u.let_go_duration, 0);
  const std::string out = s.str();
  return out.empty() ? "none" : out;
}

}  // namespace cdds::eval
