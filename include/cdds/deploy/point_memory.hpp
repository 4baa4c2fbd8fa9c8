// The footprint guard's memory of points (its step 2): the LiDAR's returns in the odometry
// frame, so that a door jamb that has left the 180-degree view is still known. Each observe()
// builds the memory anew: this scan's returns first (two joined returns filled in every
// centimetre, through a corner between them), then the remembered points this scan neither
// moved beyond `memory` metres of O nor saw through (a return from 5 cm or more beyond one, in
// the field of view). No return or no data sees through nothing: a missed return on a jamb reads
// like an open door. One point per 1 cm cell, the newest; at most kMaxPoints. With an odometry
// tolerance each point also carries its sensitivity to the odometry's scale errors (reset to the
// pose's when a return confirms it). Everything is allocated at construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cdds/deploy/footprint.hpp"
#include "cdds/deploy/guard_odometry.hpp"
#include "cdds/deploy/guard_spec.hpp"
#include "cdds/deploy/scan_returns.hpp"

namespace cdds::deploy {

class PointMemory {
 public:
  static constexpr size_t kMaxPoints = 16384;  // points remembered at most (the newest kept)

  PointMemory() = default;
  // `memory`: m, how far from O points are kept; `sensitivity`: whether points carry theirs.
  PointMemory(const ChairModel& chair, const GuardContext& context, double memory,
              bool sensitivity);

  // Forgets every point.
  void clear();
  // Builds the memory anew from a scan taken at pose `scan` (its returns, read and placed, and
  // its ranges, m), the chair being at `now` with the odometry's sensitivity `sens`.
  void update(const ScanReturns& returns, const float* ranges, const OdomPose& now,
              const OdomPose& scan, const PoseSensitivity& sens);

  size_t size() const { return x_.size(); }
  // Point i (< size()), odometry frame (m).
  double x(size_t i) const { return x_[i]; }
  double y(size_t i) const { return y_[i]; }
  // Point i's sensitivity (with `sensitivity`): m per unit scale error of the forward speed
  // (x, y), then of the rotational speed (x, y).
  const double* sensitivity(size_t i) const { return &s_[4 * i]; }

  // The building blocks of update(), public for tests: begin() starts a new memory, add() adds
  // an odometry-frame point (m) unless its 1 cm cell has one already since begin() (`always`:
  // whatever the cell holds, and without claiming it), returning whether it did; add_new() does
  // the same for a point of the scan at `scan`, with the sensitivity of the pose; commit() makes
  // the new memory the current one.
  void begin();
  bool add(double x, double y, bool always = false);
  void add_new(double x, double y, const OdomPose& scan, const PoseSensitivity& sens,
               bool always = false);
  void commit();

 private:
  // This scan's returns (joined ones filled in, through corners), the scan taken at `scan`.
  void remember_returns(const ScanReturns& returns, const OdomPose& scan,
                        const PoseSensitivity& sens);
  // The remembered points this scan neither moved out of memory nor saw through.
  void carry_over(const float* ranges, const OdomPose& now, const OdomPose& scan,
                  const PoseSensitivity& sens);
  void add_sensitivity(double svx, double svy, double swx, double swy);

  ChairModel chair_;
  Footprint footprint_;
  GuardContext ctx_;
  double memory_ = 0;    // m
  bool with_s_ = false;  // points carry sensitivities
  std::vector<double> x_, y_, s_;  // the points, odometry frame (m; s_: 4 per point)
  std::vector<double> next_x_, next_y_, next_s_;  // the memory being built
  struct Slot {
    uint64_t key = 0;    // the 1 cm cell it holds
    uint64_t stamp = 0;  // the begin() that wrote it (older: free)
  };
  std::vector<Slot> table_;  // the 1 cm de-duplication's hash table (open addressing)
  uint64_t stamp_ = 0;
};

}  // namespace cdds::deploy
