// libFuzzer target: the ROS adapter's scan mapping (cdds/ros/scan_mapping.hpp), a real LiDAR's
// LaserScan layout and ranges onto a policy's beams, as cdds_assist_node does for every scan.
// An input: one flags byte (bit 0 the laser mounted upside down, bit 1 readings below
// range_min count as too close, bits 2-3 the policy's LiDAR: the shipped policy's 360 beams over
// pi, 90 beams over 2 pi, or 1 beam over 0.1 rad), a uint16 beam count (mod 4097: the node bounds
// a message's beams before this), six float64 (angle_min, angle_increment, angle_max,
// range_min, range_max, the laser's yaw; raw bytes: NaN, infinities, zero and negative
// increments), then up to 8 scans of that many float32 ranges (raw: NaN, +-inf, negatives).
// Contract: the mapper is built or refused with a one-line InputError; a built mapper's every
// output beam is NaN (no data), +inf (no return) or a finite range in [0, max(range_max, the
// policy's range_min)], never -inf, the same for the same scan; and with the shipped policy the
// mapped scan drives act_scan to finite commands.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "cdds/deploy/policy.hpp"
#include "cdds/ros/scan_mapping.hpp"
#include "fuzz_input.hpp"

namespace {

using cdds::fuzz::take;

cdds::deploy::Policy& shipped() {
  static cdds::deploy::Policy p =
      cdds::deploy::Policy::load(CDDS_SOURCE_DIR "/policies/cdds_default.h5");
  return p;
}

[[noreturn]] void finding(const char* what, int i, float v) {
  std::fprintf(stderr, "fuzz: %s (beam %d: %g)\n", what, i, static_cast<double>(v));
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uint8_t flags = 0;
  uint16_t count16 = 0;
  double f[6];
  take(data, size, &flags, 1);
  take(data, size, &count16, 2);
  take(data, size, f, sizeof f);
  cdds::ros::ScanLayout layout;
  layout.angle_min = f[0];
  layout.angle_increment = f[1];
  layout.count = count16 % 4097;
  layout.range_min = f[3];
  layout.range_max = f[4];
  cdds::ros::LaserMount mount;
  mount.yaw = f[5];
  mount.flipped = (flags & 1) != 0;
  const bool below_min_is_close = (flags & 2) != 0;
  const int which = (flags >> 2) % 3;
  cdds::deploy::PolicyMeta meta = shipped().meta();
  if (which == 1) meta.lidar_beams = 90, meta.lidar_fov = 2 * 3.14159265358979323846;
  if (which == 2) meta.lidar_beams = 1, meta.lidar_fov = 0.1;

  std::optional<cdds::ros::ScanMapper> mapper;
  try {
    mapper.emplace(layout, f[2], mount, meta, below_min_is_close, "scan");
  } catch (const cdds::InputError& e) {
    cdds::fuzz::check_message(e);
    return 0;
  }
  const float top = static_cast<float>(std::max(layout.range_max, meta.lidar_range_min));
  std::vector<float> in(static_cast<size_t>(layout.count));
  std::vector<float> out(static_cast<size_t>(meta.lidar_beams)), again(out.size());
  if (which == 0) shipped().reset();
  for (int scan = 0; scan < 8 && size > 0; ++scan) {
    take(data, size, in.data(), in.size() * sizeof(float));
    const cdds::ros::ScanCounts c = mapper->map(in.data(), out.data());
    if (c.returns < 0 || c.no_return < 0 || c.too_close < 0 || c.no_data < 0) std::abort();
    mapper->map(in.data(), again.data());
    for (int i = 0; i < meta.lidar_beams; ++i) {
      const float v = out[static_cast<size_t>(i)];
      if (std::memcmp(&v, &again[static_cast<size_t>(i)], sizeof v) != 0)
        finding("the same scan mapped twice differs", i, v);
      if (std::isnan(v) || v == std::numeric_limits<float>::infinity()) continue;
      if (!(v >= 0 && v <= top)) finding("a mapped beam outside [0, range_max], or -inf", i, v);
    }
    if (which == 0) {
      const cdds::deploy::Command cmd = shipped().act_scan(out.data(), meta.lidar_beams, 0.5, 0.0,
                                                           0.4, 0.0);
      if (!std::isfinite(cmd.v_ref) || !std::isfinite(cmd.omega_ref))
        finding("a non-finite command from a mapped scan", -1, 0);
    }
  }
  return 0;
}
