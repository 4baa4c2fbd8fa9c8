// The footprint's clearance from the remembered points within reach (clearance.hpp).
#include "cdds/deploy/clearance.hpp"

#include <cmath>
#include <limits>

namespace cdds::deploy {

namespace {

constexpr double kSubSpacing = 0.01;  // m, between the sub-points of an uncertain point
// Poses per chunk of a floored clearance check: a command that fails is mostly refused before
// the rest of its path is looked at (its headings' cosines and sines are not even taken).
constexpr int kClearanceChunk = 16;

}  // namespace

Clearance::Clearance(const ChairModel& chair, double reach, double margin, double tolerance)
    : footprint_(chair), reach_(reach), margin_(margin), tol_(tolerance) {
  x_.reserve(PointMemory::kMaxPoints);
  y_.reserve(PointMemory::kMaxPoints);
}

void Clearance::clear() {
  x_.clear();
  y_.clear();
  unc_r_.clear();
  unc_now_.clear();
  unc_x_.clear();
  unc_y_.clear();
}

void Clearance::gather(const PointMemory& memory, const OdomPose& now,
                       const PoseSensitivity& sens) {
  clear();
  const bool tol = tol_ > 0;
  const double c = std::cos(now.theta), s = std::sin(now.theta);
  const double reach2 = reach_ * reach_;
  for (size_t i = 0; i < memory.size(); ++i) {
    const double dx = memory.x(i) - now.x, dy = memory.y(i) - now.y;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    if (lx * lx + ly * ly > reach2) continue;
    // Inside the footprint, as a return placed where the chair was at an old scan can be: not
    // an obstacle (the chair would be on it), and its clearance of 0 would let anything pass.
    if (footprint_.inside(lx, ly)) continue;
    x_.push_back(static_cast<float>(lx));
    y_.push_back(static_cast<float>(ly));
    if (!tol) continue;
    // How far the point may be from where it is kept, per unit scale error: its own
    // sensitivity less the pose's, in the chair frame. A forward-speed error moves it along
    // a (mostly the way the chair drove, which leaves a jamb beside it where it is): the point
    // stands for a segment of sub-points 1 cm apart; a rotational error is a disc around each.
    const double* m = memory.sensitivity(i);
    const double jvx = m[0] - sens.v_x + sens.v_theta * dy;
    const double jvy = m[1] - sens.v_y - sens.v_theta * dx;
    const double jwx = m[2] - sens.w_x + sens.w_theta * dy;
    const double jwy = m[3] - sens.w_y - sens.w_theta * dx;
    const double ax = tol_ * (c * jvx + s * jvy), ay = tol_ * (-s * jvx + c * jvy);
    const double a = std::hypot(ax, ay), disc = tol_ * std::hypot(jwx, jwy);
    const int pieces = a < kSubSpacing / 4 ? 0 : static_cast<int>(std::ceil(2 * a / kSubSpacing));
    const double r = disc + (pieces == 0 ? a : a / pieces);
    for (int j = 0; j <= pieces; ++j) {
      const double f = pieces == 0 ? 0.0 : -1.0 + 2.0 * j / pieces;
      const double ux = lx + f * ax, uy = ly + f * ay;
      unc_x_.push_back(static_cast<float>(ux));
      unc_y_.push_back(static_cast<float>(uy));
      unc_r_.push_back(static_cast<float>(r));
      unc_now_.push_back(static_cast<float>(std::sqrt(footprint_.outside2(ux, uy)) - r));
    }
  }
}

double Clearance::now() const {
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < x_.size(); ++i) best2 = std::min(best2, footprint_.outside2(x_[i], y_[i]));
  return std::sqrt(best2);
}

double Clearance::along(PredictedPath& path, int n, double floor) const {
  if (x_.empty() || n == 0) return std::numeric_limits<double>::infinity();
  // With a floor, only points that can come within it of a footprint on a chunk of the path
  // matter: those within half diagonal + floor of the chunk's bounding box.
  const double pad = footprint_.half_diagonal() + floor;
  const double floor2 = floor > 0 ? floor * floor : -1;
  const int chunk = floor > 0 ? kClearanceChunk : n;
  double best2 = std::numeric_limits<double>::infinity();
  for (int k0 = 0; k0 < n; k0 += chunk) {
    const int k1 = std::min(n, k0 + chunk);
    path.trig(k1);
    double lo_x, hi_x, lo_y, hi_y;
    path.box(k0, k1, &lo_x, &hi_x, &lo_y, &hi_y);
    for (size_t i = 0; i < x_.size(); ++i) {
      const double px = x_[i], py = y_[i];
      if (floor > 0 &&
          (px < lo_x - pad || px > hi_x + pad || py < lo_y - pad || py > hi_y + pad))
        continue;
      for (int k = k0; k < k1; ++k) {
        const double dx = px - path.x(k), dy = py - path.y(k);
        best2 = std::min(best2, footprint_.outside2(path.c(k) * dx + path.s(k) * dy,
                                                    -path.s(k) * dx + path.c(k) * dy));
      }
      if (best2 < floor2) return std::sqrt(best2);
    }
  }
  return std::sqrt(best2);
}

bool Clearance::uncertain_passes(PredictedPath& path, int n, double need) const {
  // Each sub-point keeps its uncertainty plus the clearance step 5 asks of all, or, if its own
  // uncertain clearance is less already, step 5's rule on that: never come closer than now.
  const size_t count = unc_x_.size();
  unc_t_.resize(count);
  double t_max = 0;
  for (size_t i = 0; i < count; ++i) {
    const double now = unc_now_[i];
    const double own = now <= 0 ? now : clearance_to_keep(now, margin_);
    const double t = std::min(need, own) + unc_r_[i];
    unc_t_[i] = static_cast<float>(t);
    t_max = std::max(t_max, t);
  }
  if (t_max <= 0 || n == 0) return true;
  const double pad = footprint_.half_diagonal() + t_max;
  for (int k0 = 0; k0 < n; k0 += kClearanceChunk) {
    const int k1 = std::min(n, k0 + kClearanceChunk);
    path.trig(k1);
    double lo_x, hi_x, lo_y, hi_y;
    path.box(k0, k1, &lo_x, &hi_x, &lo_y, &hi_y);
    for (size_t i = 0; i < count; ++i) {
      const double t = unc_t_[i];
      if (t <= 0) continue;
      const double px = unc_x_[i], py = unc_y_[i];
      if (px < lo_x - pad || px > hi_x + pad || py < lo_y - pad || py > hi_y + pad) continue;
      const double t2 = t * t;
      for (int k = k0; k < k1; ++k) {
        const double dx = px - path.x(k), dy = py - path.y(k);
        if (footprint_.outside2(path.c(k) * dx + path.s(k) * dy,
                                -path.s(k) * dx + path.c(k) * dy) < t2)
          return false;
      }
    }
  }
  return true;
}

}  // namespace cdds::deploy
