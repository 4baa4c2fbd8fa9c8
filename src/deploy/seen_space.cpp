// Space the footprint guard knows to be free (seen_space.hpp): what it marks on its FreeSpace
// grid and how it checks a predicted path's edge against it.
#include "cdds/deploy/seen_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cdds::deploy {

namespace {

// The cells (m) and window (cells a side, 5.12 m), how far from the LiDAR a beam marks (m), and
// how far around the footprint where it stands a command may take the footprint's edge without
// known free space (m): a rounding tolerance, no more, since where the footprint stands is
// marked at every observe and any tolerance can be taken again at every step (1 cm let a slow
// turn creep the rear into an unseen face 1 mm away).
constexpr double kFreeCell = 0.04;
constexpr int kFreeSide = 128;
constexpr double kSeenRange = 2.0;
constexpr double kKnownSkip = 0.001;

}  // namespace

SeenSpace::SeenSpace(const ChairModel& chair)
    : chair_(chair), footprint_(chair), free_(kFreeCell, kFreeSide) {
  // The footprint's edge, walked corner to corner, a point at least every cell.
  const double hl = chair_.length / 2, hw = chair_.width / 2;
  const std::array<double, 5> cx = {hl, -hl, -hl, hl, hl}, cy = {hw, hw, -hw, -hw, hw};
  for (size_t e = 0; e < 4; ++e) {
    const double dx = cx[e + 1] - cx[e], dy = cy[e + 1] - cy[e];
    const int pieces = static_cast<int>(std::ceil(std::hypot(dx, dy) / kFreeCell));
    for (int k = 0; k < pieces; ++k) {
      outline_x_.push_back(cx[e] + dx * k / pieces);
      outline_y_.push_back(cy[e] + dy * k / pieces);
    }
  }
  seen_i_.resize(outline_x_.size());
  seen_j_.resize(outline_x_.size());
}

void SeenSpace::clear() { free_.clear(); }

void SeenSpace::mark_footprint(const OdomPose& now, double grow) {
  free_.mark_rectangle(now.x, now.y, std::cos(now.theta), std::sin(now.theta),
                       chair_.length / 2 + grow, chair_.width / 2 + grow);
}

void SeenSpace::mark_rays(const ScanReturns& returns, const OdomPose& scan) {
  const double x = scan.x, y = scan.y, c = std::cos(scan.theta), s = std::sin(scan.theta);
  for (int g = 0; g < returns.groups(); ++g) {
    if (!returns.returned(g)) continue;
    const double r = std::min(returns.range(g), kSeenRange);
    const double ex = chair_.lidar_x + r * returns.beam_cos(g);
    const double ey = chair_.lidar_y + r * returns.beam_sin(g);
    free_.mark_segment(x + c * chair_.lidar_x - s * chair_.lidar_y,
                       y + s * chair_.lidar_x + c * chair_.lidar_y, x + c * ex - s * ey,
                       y + s * ex + c * ey);
  }
}

bool SeenSpace::known_free(const OdomPose& now, double x, double y) const {
  const double c = std::cos(now.theta), s = std::sin(now.theta);
  return free_.known_free(now.x + c * x - s * y, now.y + s * x + c * y);
}

bool SeenSpace::path_known_free(const OdomPose& now, PredictedPath& path, int n,
                                double x_limit) const {
  path.trig(n);
  const double c = std::cos(now.theta), s = std::sin(now.theta);
  const double skip2 = kKnownSkip * kKnownSkip;
  // An edge point moves less than a cell between two poses: its cell, once found known free,
  // is not looked up again while it stays in it.
  std::fill(seen_i_.begin(), seen_i_.end(), std::numeric_limits<int64_t>::min());
  for (int k = 0; k < n; ++k) {
    const double px = path.x(k), py = path.y(k), pc = path.c(k), ps = path.s(k);
    for (size_t i = 0; i < outline_x_.size(); ++i) {
      // The edge point in the current chair frame, then in the odometry frame.
      const double x = px + pc * outline_x_[i] - ps * outline_y_[i];
      const double y = py + ps * outline_x_[i] + pc * outline_y_[i];
      if (x >= x_limit || footprint_.outside2(x, y) <= skip2) continue;
      const int64_t ci = free_.index(now.x + c * x - s * y);
      const int64_t cj = free_.index(now.y + s * x + c * y);
      if (ci == seen_i_[i] && cj == seen_j_[i]) continue;
      if (!free_.known_free_cell(ci, cj)) return false;
      seen_i_[i] = ci;
      seen_j_[i] = cj;
    }
  }
  return true;
}

}  // namespace cdds::deploy
