// Noise-free scans of line segments, for the footprint guard's tests and its parts'.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "cdds/deploy/guard_spec.hpp"

namespace cdds::deploy::guard_test {

struct Segment {
  double x0, y0, x1, y1;  // m, world frame
};

// A noise-free scan of `segments` from a chair at (x, y, theta) (m, m, rad): the ray of each
// beam from the LiDAR mount to the nearest segment, range_max where it hits none.
inline std::vector<float> scan_of(const std::vector<Segment>& segments, double x, double y,
                                  double theta, const ChairModel& chair = {},
                                  const GuardContext& ctx = {}) {
  const double ox = x + chair.lidar_x * std::cos(theta) - chair.lidar_y * std::sin(theta);
  const double oy = y + chair.lidar_x * std::sin(theta) + chair.lidar_y * std::cos(theta);
  std::vector<float> ranges(static_cast<size_t>(ctx.beams));
  for (int i = 0; i < ctx.beams; ++i) {
    const double a = theta - ctx.fov / 2 + (i + 0.5) * ctx.fov / ctx.beams;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = ctx.range_max;
    for (const Segment& s : segments) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double t = ((s.x0 - ox) * ey - (s.y0 - oy) * ex) / den;  // along the ray
      const double u = ((s.x0 - ox) * dy - (s.y0 - oy) * dx) / den;  // along the segment
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    ranges[static_cast<size_t>(i)] = static_cast<float>(best);
  }
  return ranges;
}

}  // namespace cdds::deploy::guard_test
