// The footprint guard's point memory (point_memory.hpp): this scan's returns and the remembered
// points it keeps, one per 1 cm cell, in the odometry frame.
#include "cdds/deploy/point_memory.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::deploy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCell = 0.01;       // m, de-duplication cell, and the fill's spacing
constexpr double kSeeThrough = 0.05;  // m, a beam this much beyond a point clears it
// The de-duplication table's slots: twice kMaxPoints, so that it is at most half full.
constexpr size_t kTableSlots = 2 * PointMemory::kMaxPoints;

}  // namespace

PointMemory::PointMemory(const ChairModel& chair, const GuardContext& context, double memory,
                         bool sensitivity)
    : chair_(chair), footprint_(chair), ctx_(context), memory_(memory), with_s_(sensitivity) {
  for (std::vector<double>* b : {&x_, &y_, &next_x_, &next_y_}) b->reserve(kMaxPoints);
  table_.assign(kTableSlots, Slot{});
}

void PointMemory::clear() {
  x_.clear();
  y_.clear();
  s_.clear();
}

void PointMemory::begin() {
  ++stamp_;
  next_x_.clear();
  next_y_.clear();
  next_s_.clear();
}

void PointMemory::commit() {
  x_.swap(next_x_);
  y_.swap(next_y_);
  s_.swap(next_s_);
}

bool PointMemory::add(double x, double y, bool always) {
  if (next_x_.size() >= kMaxPoints) return false;
  if (always) {  // the cell stays free for another point
    next_x_.push_back(x);
    next_y_.push_back(y);
    return true;
  }
  const int64_t i = static_cast<int64_t>(std::floor(x / kCell));
  const int64_t j = static_cast<int64_t>(std::floor(y / kCell));
  const uint64_t key = (static_cast<uint64_t>(i + (int64_t{1} << 30)) << 32) |
                       (static_cast<uint64_t>(j + (int64_t{1} << 30)) & 0xffffffffULL);
  // Cells go in blocks of 8 x 8: a block's 64 slots lie together, in a place hashed from the
  // block, so that the points of one surface, kept one after another, probe slots near each
  // other (in cache) while blocks spread over the table.
  const size_t mask = table_.size() - 1;
  const uint64_t block = (static_cast<uint64_t>(i >> 3) * 0x9E3779B97F4A7C15ULL) ^
                         (static_cast<uint64_t>(j >> 3) * 0xC2B2AE3D27D4EB4FULL);
  size_t h = ((static_cast<size_t>(block >> 40) << 6) | static_cast<size_t>((i & 7) << 3 | (j & 7))) &
             mask;
  while (table_[h].stamp == stamp_ && table_[h].key != key) h = (h + 1) & mask;
  if (table_[h].stamp == stamp_) return false;  // the cell has a (newer) point already
  table_[h] = {key, stamp_};
  next_x_.push_back(x);
  next_y_.push_back(y);
  return true;
}

void PointMemory::add_sensitivity(double svx, double svy, double swx, double swy) {
  next_s_.push_back(svx);
  next_s_.push_back(svy);
  next_s_.push_back(swx);
  next_s_.push_back(swy);
}

void PointMemory::add_new(double x, double y, const OdomPose& scan, const PoseSensitivity& sens,
                          bool always) {
  // A point of this scan: with sensitivities, its own is the scan pose's (that of the pose now,
  // a period or two off at most, to first order).
  if (!add(x, y, always) || !with_s_) return;
  add_sensitivity(sens.v_x - sens.v_theta * (y - scan.y), sens.v_y + sens.v_theta * (x - scan.x),
                  sens.w_x - sens.w_theta * (y - scan.y), sens.w_y + sens.w_theta * (x - scan.x));
}

void PointMemory::update(const ScanReturns& returns, const float* ranges, const OdomPose& now,
                         const OdomPose& scan, const PoseSensitivity& sens) {
  begin();
  remember_returns(returns, scan, sens);  // first: they win their cells
  carry_over(ranges, now, scan, sens);
  commit();
}

void PointMemory::remember_returns(const ScanReturns& returns, const OdomPose& scan,
                                   const PoseSensitivity& sens) {
  const double sc = std::cos(scan.theta), ss = std::sin(scan.theta);
  // Two neighbouring returns closer than 15 cm are taken as one surface, filled in every kCell:
  // a wall seen at a glancing angle has its returns centimetres apart, and a footprint corner
  // could otherwise pass between them. Where the two faces of a corner meet between them, the
  // fill goes through the corner, not along the chord that cuts it.
  auto fill = [&](double x0, double y0, double x1, double y1) {
    const int pieces = static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0) / kCell));
    for (int j = 1; j < pieces; ++j) {
      const double qx = x0 + (x1 - x0) * j / pieces, qy = y0 + (y1 - y0) * j / pieces;
      add_new(scan.x + sc * qx - ss * qy, scan.y + ss * qx + sc * qy, scan, sens);
    }
  };
  for (int g = 0; g < returns.groups(); ++g) {
    if (!returns.returned(g)) continue;
    if (returns.joined(g - 1)) {
      double cx = 0, cy = 0;
      if (returns.corner(g - 1, &cx, &cy)) {
        // Kept whatever else its cell holds: a point a few millimetres behind the tip would
        // otherwise stand for it.
        add_new(scan.x + sc * cx - ss * cy, scan.y + ss * cx + sc * cy, scan, sens, true);
        fill(returns.x(g - 1), returns.y(g - 1), cx, cy);
        fill(cx, cy, returns.x(g), returns.y(g));
      } else {
        fill(returns.x(g - 1), returns.y(g - 1), returns.x(g), returns.y(g));
      }
    }
    const double gx = returns.x(g), gy = returns.y(g);
    add_new(scan.x + sc * gx - ss * gy, scan.y + ss * gx + sc * gy, scan, sens);
  }
}

void PointMemory::carry_over(const float* ranges, const OdomPose& now, const OdomPose& scan,
                             const PoseSensitivity& sens) {
  const double c = std::cos(now.theta), s = std::sin(now.theta);
  const double sc = std::cos(scan.theta), ss = std::sin(scan.theta);
  const double memory2 = memory_ * memory_;
  for (size_t i = 0; i < x_.size(); ++i) {
    const double dx = x_[i] - now.x, dy = y_[i] - now.y;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    if (lx * lx + ly * ly > memory2) continue;
    // Inside the footprint: not an obstacle (the chair would be on it), but range noise.
    if (footprint_.inside(lx, ly)) continue;
    // Its bearing and range from the LiDAR where the scan was taken.
    const double tx = x_[i] - scan.x, ty = y_[i] - scan.y;
    const double bx = sc * tx + ss * ty - chair_.lidar_x, by = -ss * tx + sc * ty - chair_.lidar_y;
    // Behind the LiDAR (bx <= 0) is outside a view of at most 180 degrees: no atan2 needed.
    const double bearing = bx > 0 || ctx_.fov > kPi ? std::atan2(by, bx) : kPi;
    bool confirmed = false;
    if (std::abs(bearing) < ctx_.fov / 2) {
      const int beam = std::min(
          ctx_.beams - 1, static_cast<int>((bearing + ctx_.fov / 2) / ctx_.fov * ctx_.beams));
      // Seen through only by a return from beyond it: no return (+inf, range_max) or no data
      // (NaN) keeps it, since a missed return on the jamb reads the same as an open door.
      const float r = ranges[beam];
      const double dist = std::hypot(bx, by);
      if (r < ctx_.range_max && r > dist + kSeeThrough) continue;
      // A return at about its range confirms it: where it stands is this scan's, to within
      // kSeeThrough, and nearer than the surface if off it (odometry tolerance).
      confirmed = with_s_ && r < ctx_.range_max && r >= dist - kSeeThrough;
    }
    if (confirmed) {
      add_new(x_[i], y_[i], scan, sens);
    } else if (add(x_[i], y_[i]) && with_s_) {
      add_sensitivity(s_[4 * i], s_[4 * i + 1], s_[4 * i + 2], s_[4 * i + 3]);
    }
  }
}

}  // namespace cdds::deploy
