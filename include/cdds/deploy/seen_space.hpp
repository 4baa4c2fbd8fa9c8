// Space the footprint guard knows to be free (its step 7, with seen_only): the remembered
// points are only what the LiDAR has hit, and a box's face it never looked at is not among them.
// So the guard also marks, on a FreeSpace grid (4 cm cells, a 5.12 m window) in the odometry
// frame, where the footprint has been (at a run's start grown by start_free) and where a beam
// has gone through to its return within 2 m of the LiDAR (a beam without a return marks
// nothing), and asks whether a predicted path keeps the footprint's edge in that space wherever
// it is behind the LiDAR and more than 1 mm outside where the footprint stands.
#pragma once

#include <cstdint>
#include <vector>

#include "cdds/deploy/footprint.hpp"
#include "cdds/deploy/free_space.hpp"
#include "cdds/deploy/guard_odometry.hpp"
#include "cdds/deploy/guard_spec.hpp"
#include "cdds/deploy/predicted_path.hpp"
#include "cdds/deploy/scan_returns.hpp"

namespace cdds::deploy {

class SeenSpace {
 public:
  SeenSpace() = default;  // nothing is known free
  explicit SeenSpace(const ChairModel& chair);

  // Forgets every cell.
  void clear();
  // Marks the footprint at pose `now` grown by `grow` (m) on every side as free.
  void mark_footprint(const OdomPose& now, double grow);
  // Marks each returned beam of a scan taken at pose `scan` as free, from the LiDAR to its
  // return or 2 m, whichever is nearer.
  void mark_rays(const ScanReturns& returns, const OdomPose& scan);
  // Whether (x ahead, y left of O, m, chair frame at `now`) is known free.
  bool known_free(const OdomPose& now, double x, double y) const;
  // Whether the footprint's edge along the first n poses of `path` (chair frame at `now`) stays
  // in known free space where it is behind x_limit (m, that frame) and more than 1 mm outside
  // the footprint where it stands.
  bool path_known_free(const OdomPose& now, PredictedPath& path, int n, double x_limit) const;

 private:
  ChairModel chair_;
  Footprint footprint_;
  FreeSpace free_;                             // odometry frame
  std::vector<double> outline_x_, outline_y_;  // m, points along the footprint's edge
  // path_known_free's scratch: per edge point, the free-space cell last found known free.
  mutable std::vector<int64_t> seen_i_, seen_j_;
};

}  // namespace cdds::deploy
