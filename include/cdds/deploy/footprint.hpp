// The chair's footprint as the guard sees it: a rectangle centred on O (the point between the
// drive wheels), length along the heading. Every part of the guard measures points against it
// (inside: range noise, not an obstacle; outside2: the clearance). Header only: these are
// called per point and per pose in the guard's inner loops.
#pragma once

#include <algorithm>
#include <cmath>

#include "cdds/deploy/guard_spec.hpp"

namespace cdds::deploy {

struct Footprint {
  Footprint() = default;
  explicit Footprint(const ChairModel& c) : half_length(c.length / 2), half_width(c.width / 2) {}

  double half_length = 0.55;  // m, half the footprint's length (along the heading)
  double half_width = 0.35;   // m, half its width

  // m, the farthest a footprint point is from O.
  double half_diagonal() const { return std::hypot(half_length, half_width); }
  // Whether (x, y) (m ahead, m left of O, in the footprint's frame) lies strictly inside.
  bool inside(double x, double y) const {
    return std::abs(x) < half_length && std::abs(y) < half_width;
  }
  // Squared distance (m^2) of (x, y) (m, the footprint's frame) to the footprint, 0 inside.
  double outside2(double x, double y) const {
    const double ex = std::max(std::abs(x) - half_length, 0.0);
    const double ey = std::max(std::abs(y) - half_width, 0.0);
    return ex * ex + ey * ey;
  }
};

}  // namespace cdds::deploy
