// One scan's returns as the footprint guard reads them (its step 2, before anything is
// remembered): the beams in groups spanning at most 1 degree, each group's nearest return as a
// point in the chair frame of the pose the scan was taken from; a return clipped to range_min
// placed 1 mm outside the footprint along its beam (something is at most that close), and which
// neighbouring returns are one surface (less than 15 cm apart) or straddle a convex corner.
// No return (range_max, +inf) and no data (NaN) give no point: a missed return is not free space.
#pragma once

#include <cstddef>
#include <vector>

#include "cdds/deploy/footprint.hpp"
#include "cdds/deploy/guard_odometry.hpp"
#include "cdds/deploy/guard_spec.hpp"

namespace cdds::deploy {

class ScanReturns {
 public:
  ScanReturns() = default;
  ScanReturns(const ChairModel& chair, const GuardContext& context);

  // Reads a scan (`beams` ranges, m): each group's return, in the chair frame at the scan.
  void read(const float* ranges);
  // A scan taken at pose `scan` while the chair is at `now` (odometry frame): a return clipped
  // to range_min is something at the LiDAR's window now, so its point is moved to where that
  // is now, in the scan's frame (placed where the chair was, it could lie inside the footprint).
  void place_near(const OdomPose& now, const OdomPose& scan);

  int groups() const { return static_cast<int>(ok_.size()); }
  int stride() const { return stride_; }  // beams per group
  bool returned(int g) const { return ok_[static_cast<size_t>(g)] != 0; }
  // Group g's return (m ahead, m left of O), chair frame at the scan; only if returned(g).
  double x(int g) const { return x_[static_cast<size_t>(g)]; }
  double y(int g) const { return y_[static_cast<size_t>(g)]; }
  // Group g's beam: the range (m) from the LiDAR read (or placed, if clipped), and the
  // cosine and sine of its bearing from the LiDAR's axis; only if returned(g).
  double range(int g) const { return range_[static_cast<size_t>(g)]; }
  double beam_cos(int g) const { return beam_c_[beam_index(g)]; }
  double beam_sin(int g) const { return beam_s_[beam_index(g)]; }
  // Whether groups g and g + 1 both returned, less than 15 cm apart (one surface).
  bool joined(int g) const;
  // Whether groups g and g + 1 (joined) straddle a convex corner pointing at the LiDAR: the
  // face through groups g - 1 and g meets the face through g + 1 and g + 2 between the two
  // beams, nearer the LiDAR than their chord; (*cx, *cy) is that corner, chair frame (m).
  bool corner(int g, double* cx, double* cy) const;

 private:
  size_t beam_index(int g) const { return static_cast<size_t>(beam_[static_cast<size_t>(g)]); }
  // The range (m) at which a return clipped to range_min is kept along a beam of this bearing
  // (rad, from the LiDAR): the first point 1 mm outside the footprint, at most range_min.
  double too_close(double bearing) const;

  ChairModel chair_;
  Footprint footprint_;
  GuardContext ctx_;
  int stride_ = 1;
  std::vector<double> beam_c_, beam_s_;  // cosine and sine of each beam's bearing
  std::vector<double> x_, y_;            // m, each group's return, chair frame at the scan
  std::vector<double> range_;            // m, each group's range
  std::vector<int> beam_;                // each group's nearest beam
  std::vector<char> ok_, near_;          // whether it returned; whether clipped to range_min
};

}  // namespace cdds::deploy
