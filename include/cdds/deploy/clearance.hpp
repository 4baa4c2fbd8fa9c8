// The footprint's clearance (the guard's steps 3 and 5): the remembered points within reach
// (the footprint's half diagonal + the farthest a prediction can take O + the margin), moved
// into the current chair frame, and the least distance of one to the footprint, now or along a
// predicted path. With an odometry tolerance each point stands for the region the odometry's
// scale errors may have moved it over (a segment of sub-points 1 cm apart, each with a disc),
// and a path passes if it keeps every sub-point's disc plus the clearance asked of all.
#pragma once

#include <algorithm>
#include <vector>

#include "cdds/deploy/footprint.hpp"
#include "cdds/deploy/guard_odometry.hpp"
#include "cdds/deploy/point_memory.hpp"
#include "cdds/deploy/predicted_path.hpp"

namespace cdds::deploy {

// m: no command brings the footprint closer than this to a point (unless closer already).
constexpr double kClearanceFloor = 0.01;

// The clearance (m) a command must keep when the clearance now is `now` (m), with the guard's
// margin (m): the margin, or inside it half of what there is, never below kClearanceFloor (or
// below `now`, if closer still).
inline double clearance_to_keep(double now, double margin) {
  return std::min(margin, std::max(now / 2, std::min(now, kClearanceFloor)));
}

class Clearance {
 public:
  Clearance() = default;
  // `reach`: m, points farther from O are ignored; `margin`: m, the guard's; `tolerance`: the
  // odometry's scale error allowed for (0: off).
  Clearance(const ChairModel& chair, double reach, double margin, double tolerance);

  // Forgets the points.
  void clear();
  // Takes the points of `memory` within reach of the chair at `now`, whose odometry has the
  // sensitivity `sens`, into the current chair frame.
  void gather(const PointMemory& memory, const OdomPose& now, const PoseSensitivity& sens);

  bool empty() const { return x_.empty(); }
  int points() const { return static_cast<int>(x_.size()); }
  // The least distance (m) of a point to the footprint at rest now; +inf without points.
  double now() const;
  // The least distance (m) of a point to the footprint along the first n poses of `path`;
  // +inf without points or poses. With a `floor` > 0 it skips the points that cannot come
  // that close and stops once below it: the result is then exact only below the floor, and
  // otherwise some value at or above it.
  double along(PredictedPath& path, int n, double floor) const;
  // With a tolerance: whether the first n poses of `path` keep every sub-point's uncertainty
  // plus `need` (m), or less for a sub-point already nearer (clearance_to_keep on its own).
  bool uncertain_passes(PredictedPath& path, int n, double need) const;

 private:
  Footprint footprint_;
  double reach_ = 0;   // m
  double margin_ = 0;  // m
  double tol_ = 0;     // m per m driven, rad per rad turned
  std::vector<float> x_, y_;  // m, points within reach, current chair frame
  // With a tolerance: the sub-points (m, chair frame), each one's uncertainty (m) and
  // clearance now (m, less its uncertainty), and uncertain_passes' thresholds (m).
  std::vector<float> unc_x_, unc_y_, unc_r_, unc_now_;
  mutable std::vector<float> unc_t_;
};

}  // namespace cdds::deploy
