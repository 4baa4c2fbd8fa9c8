// One scan's returns for the footprint guard (scan_returns.hpp): beam groups, returns clipped
// to range_min, surfaces and corners between neighbouring returns.
#include "cdds/deploy/scan_returns.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::deploy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPointSpacing = kPi / 180;  // rad, widest beam group of one point
constexpr double kTooClose = 0.001;  // m off the footprint, where a too-close return goes
constexpr double kJoin = 0.15;       // m: neighbouring returns closer than this are one surface
constexpr double kCornerTurn = 0.17;  // sine of the least turn (10 degrees) between two faces

}  // namespace

ScanReturns::ScanReturns(const ChairModel& chair, const GuardContext& context)
    : chair_(chair), footprint_(chair), ctx_(context) {
  stride_ = std::max(1, static_cast<int>(std::floor(kPointSpacing * ctx_.beams / ctx_.fov)));
  beam_c_.resize(static_cast<size_t>(ctx_.beams));
  beam_s_.resize(static_cast<size_t>(ctx_.beams));
  for (int i = 0; i < ctx_.beams; ++i) {
    const double a = -ctx_.fov / 2 + (i + 0.5) * ctx_.fov / ctx_.beams;
    beam_c_[static_cast<size_t>(i)] = std::cos(a);
    beam_s_[static_cast<size_t>(i)] = std::sin(a);
  }
  const size_t groups = static_cast<size_t>((ctx_.beams + stride_ - 1) / stride_);
  for (std::vector<double>* v : {&x_, &y_, &range_}) v->assign(groups, 0.0);
  beam_.assign(groups, 0);
  ok_.assign(groups, 0);
  near_.assign(groups, 0);
}

double ScanReturns::too_close(double bearing) const {
  // March out along the beam from the mount to the first point kTooClose off the footprint.
  const double dx = std::cos(bearing), dy = std::sin(bearing);
  for (double r = 0; r < ctx_.range_min; r += kTooClose / 2) {
    if (footprint_.outside2(chair_.lidar_x + r * dx, chair_.lidar_y + r * dy) >=
        kTooClose * kTooClose)
      return r;
  }
  return ctx_.range_min;
}

void ScanReturns::read(const float* ranges) {
  int g = 0;
  for (int first = 0; first < ctx_.beams; first += stride_, ++g) {
    const size_t k = static_cast<size_t>(g);
    ok_[k] = 0;
    int best = -1;
    const int last = std::min(first + stride_, ctx_.beams);
    for (int i = first; i < last; ++i) {
      const float r = ranges[i];
      if (!(r < ctx_.range_max)) continue;  // no return, +inf or NaN
      if (best < 0 || r < ranges[best]) best = i;
    }
    // No return (or no data) is not free space: glass, black or glossy surfaces, glancing
    // incidence and dropouts all read so. Nothing is learnt from the group.
    if (best < 0) continue;
    const double a = -ctx_.fov / 2 + (best + 0.5) * ctx_.fov / ctx_.beams;
    // (The scan is float: its clipped ranges may sit a rounding above the double range_min.)
    const bool near = !(ranges[best] > ctx_.range_min + 1e-6);
    const double range = near ? too_close(a) : ranges[best];
    const size_t b = static_cast<size_t>(best);
    ok_[k] = 1;
    near_[k] = near;
    beam_[k] = best;
    range_[k] = range;
    x_[k] = chair_.lidar_x + range * beam_c_[b];
    y_[k] = chair_.lidar_y + range * beam_s_[b];
  }
}

void ScanReturns::place_near(const OdomPose& now, const OdomPose& scan) {
  if (scan.x == now.x && scan.y == now.y && scan.theta == now.theta) return;  // same pose
  const double c = std::cos(now.theta), s = std::sin(now.theta);
  const double sc = std::cos(scan.theta), ss = std::sin(scan.theta);
  for (size_t k = 0; k < ok_.size(); ++k) {
    if (!ok_[k] || !near_[k]) continue;
    // Too close to tell where: something at the LiDAR's window, taken as touching the
    // footprint now.
    const double gx = x_[k], gy = y_[k];
    const double wx = now.x + c * gx - s * gy - scan.x, wy = now.y + s * gx + c * gy - scan.y;
    x_[k] = sc * wx + ss * wy;
    y_[k] = -ss * wx + sc * wy;
  }
}

bool ScanReturns::joined(int g) const {
  if (g < 0 || g + 1 >= groups()) return false;
  const size_t a = static_cast<size_t>(g), b = a + 1;
  return ok_[a] && ok_[b] && std::hypot(x_[b] - x_[a], y_[b] - y_[a]) < kJoin;
}

bool ScanReturns::corner(int g, double* cx, double* cy) const {
  // Face A through the returns of groups g - 1 and g, face B through those of g + 1 and g + 2,
  // each joined to the next; their intersection, beyond g on A and before g + 1 on B.
  if (!joined(g - 1) || !joined(g) || !joined(g + 1)) return false;
  const size_t a = static_cast<size_t>(g), b = a + 1;
  const double ax = x_[a], ay = y_[a], bx = x_[b], by = y_[b];
  const double dax = ax - x_[a - 1], day = ay - y_[a - 1];  // along A, toward g
  const double dbx = bx - x_[b + 1], dby = by - y_[b + 1];  // along B, toward g + 1
  const double den = dax * dby - day * dbx;
  // Faces turning by less than kCornerTurn are one flat surface (and its rounding).
  if (std::abs(den) <= kCornerTurn * std::hypot(dax, day) * std::hypot(dbx, dby)) return false;
  // a + t da = b + u db
  const double t = ((bx - ax) * dby - (by - ay) * dbx) / den;
  const double u = ((bx - ax) * day - (by - ay) * dax) / den;
  if (!(t > 0 && u > 0)) return false;
  const double x = ax + t * dax, y = ay + t * day;
  // The corner lies between the two beams, on the LiDAR's side of the chord (a convex corner
  // pointing at it: the chord is farther than the surface), and within the gap of the chord
  // (else the faces are too nearly parallel for their intersection to mean anything): half the
  // chord is as far as a right-angled corner between the two returns can stand out.
  const double ox = chair_.lidar_x, oy = chair_.lidar_y;
  const double side = (ax - ox) * (by - oy) - (ay - oy) * (bx - ox);
  if (((ax - ox) * (y - oy) - (ay - oy) * (x - ox) <= 0) == (side > 0)) return false;
  if (((x - ox) * (by - oy) - (y - oy) * (bx - ox) <= 0) == (side > 0)) return false;
  const double ex = bx - ax, ey = by - ay, chord = std::hypot(ex, ey);
  const double bulge = (ex * (y - ay) - ey * (x - ax)) / chord;  // left of a -> b, m
  const double lidar_side = ex * (oy - ay) - ey * (ox - ax);
  if (bulge * lidar_side <= 0 || std::abs(bulge) > chord / 2) return false;
  *cx = x;
  *cy = y;
  return true;
}

}  // namespace cdds::deploy
