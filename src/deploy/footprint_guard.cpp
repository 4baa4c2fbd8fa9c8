#include "cdds/deploy/footprint_guard.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cdds::deploy {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPointSpacing = kPi / 180;  // rad, widest beam group of one stored point
constexpr double kCell = 0.01;               // m, de-duplication cell
constexpr double kFloor = 0.01;              // m, but no command brings it closer than this
constexpr double kTooClose = 0.001;         // m off the footprint, where a too-close return goes
constexpr double kJoin = 0.15;  // m: neighbouring returns closer than this are one surface
constexpr double kSubSpacing = 0.01;  // m, between the sub-points of an uncertain point
constexpr double kSeeThrough = 0.05;         // m, a beam this much beyond a point clears it
constexpr double kCornerTurn = 0.17;  // sine of the least turn (10 degrees) between two faces
constexpr size_t kMaxPoints = 16384;         // points remembered at most (the newest kept)
// The de-duplication table's slots: twice kMaxPoints, so that it is at most half full.
constexpr size_t kTableSlots = 2 * kMaxPoints;
// The footprint may move at most this fraction of the margin between two prediction samples.
constexpr double kSampleFraction = 0.5;
constexpr int kMaxSamples = 1000;  // prediction samples at most
constexpr int kMaxPerUpdate = 5;   // prediction samples per motor update, at most
// Poses per chunk of a floored clearance check: a command that fails is mostly refused before
// the rest of its path is looked at (its headings' cosines and sines are not even taken).
constexpr int kClearanceChunk = 16;
constexpr double kStopped = 1e-3;        // rad/s: a wheel speed the prediction counts as stopped
// Back-up (step 6): a command asks to go forward above this share of v_max; the chair is at
// rest below this measured speed (m/s).
constexpr double kForwardShare = 0.05;
constexpr double kAtRest = 0.02;
// Known free space (step 7): its cells (m) and window (cells a side, 5.12 m), how far from the
// LiDAR a beam marks it (m), and how far around the footprint where it stands a command may
// take the footprint's edge without it (m): a rounding tolerance, no more, since where the
// footprint stands is marked at every observe and any tolerance can be taken again at every
// step (1 cm let a slow turn creep the rear into an unseen face 1 mm away).
constexpr double kFreeCell = 0.04;
constexpr int kFreeSide = 128;
constexpr double kSeenRange = 2.0;
constexpr double kKnownSkip = 0.001;

// Moves the pose (x, y, theta) along the arc of constant (v, omega) for dt seconds.
void integrate(double v, double omega, double dt, double* x, double* y, double* theta) {
  const double dth = omega * dt;
  if (std::abs(dth) < 1e-9) {
    *x += v * dt * std::cos(*theta);
    *y += v * dt * std::sin(*theta);
  } else {
    const double r = v / omega;
    *x += r * (std::sin(*theta + dth) - std::sin(*theta));
    *y -= r * (std::cos(*theta + dth) - std::cos(*theta));
  }
  *theta += dth;
}

// Moves the pose (x, y, theta) as the simulator's sub-step does: dt seconds straight along the
// heading at (v, omega)'s start, of cosine and sine (c, s), the heading turning at omega
// meanwhile.
void move(double v, double omega, double dt, double c, double s, double* x, double* y,
          double* theta) {
  *x += v * dt * c;
  *y += v * dt * s;
  *theta += omega * dt;
}

// The wheel speed references (rad/s) of a command (m/s, rad/s), clamped as the motors clamp
// them: w_R = (V + Omega d) / R, w_L = (V - Omega d) / R.
void wheel_references(double v, double omega, const ChairModel& c, double* left, double* right) {
  const double limit = c.wheel_speed_max;
  *left = std::min(std::max((v - omega * c.half_track) / c.wheel_radius, -limit), limit);
  *right = std::min(std::max((v + omega * c.half_track) / c.wheel_radius, -limit), limit);
}

// One wheel's next speed (rad/s) under the motor model over one motor update: first-order lag
// toward the reference, the change limited to accel * dt, the speed to [-speed_max, speed_max].
double respond(double w, double reference, const FootprintGuard::MotorStep& m) {
  const double next = m.lag ? reference + (w - reference) * m.decay : reference;
  const double moved = w + std::min(std::max(next - w, -m.limit), m.limit);
  return std::min(std::max(moved, -m.speed_max), m.speed_max);
}

}  // namespace

FootprintGuard::MotorStep::MotorStep(const ChairModel& c, double dt)
    : lag(c.motor_tau > 0),
      decay(lag ? std::exp(-dt / c.motor_tau) : 0.0),
      limit(c.wheel_accel_max * dt),
      speed_max(c.wheel_speed_max) {}

FootprintGuard::FootprintGuard(const GuardSpec& spec, const ChairModel& chair,
                               const GuardContext& context)
    : spec_(spec),
      chair_(chair),
      ctx_(context),
      motor_(chair, context.control_period / chair.motor_steps) {
  if (!enabled()) return;
  odom_tol_ = spec_.odometry_tolerance;
  stride_ = std::max(1, static_cast<int>(std::floor(kPointSpacing * ctx_.beams / ctx_.fov)));
  // The farthest the prediction can take O: full speed for the horizon and the lag, then
  // braking at the acceleration limit.
  const double v = ctx_.v_max;
  reach_ = std::hypot(chair_.length / 2, chair_.width / 2) +
           v * (spec_.horizon + chair_.motor_tau) +
           v * v / (2 * chair_.wheel_accel_max * chair_.wheel_radius) + spec_.margin;
  for (std::vector<double>* b : {&map_x_, &map_y_, &next_x_, &next_y_}) b->reserve(kMaxPoints);
  table_.assign(kTableSlots, Slot{});
  for (std::vector<double>* p : {&path_x_, &path_y_, &path_th_, &path_c_, &path_s_})
    p->assign(static_cast<size_t>(kMaxSamples), 0.0);
  beam_c_.resize(static_cast<size_t>(ctx_.beams));
  beam_s_.resize(static_cast<size_t>(ctx_.beams));
  for (int i = 0; i < ctx_.beams; ++i) {
    const double a = -ctx_.fov / 2 + (i + 0.5) * ctx_.fov / ctx_.beams;
    beam_c_[static_cast<size_t>(i)] = std::cos(a);
    beam_s_[static_cast<size_t>(i)] = std::sin(a);
  }
  work_x_.reserve(kMaxPoints);
  const size_t groups = static_cast<size_t>((ctx_.beams + stride_ - 1) / stride_);
  group_x_.assign(groups, 0.0);
  group_y_.assign(groups, 0.0);
  group_ok_.assign(groups, 0);
  work_y_.reserve(kMaxPoints);
  if (spec_.seen_only) {
    free_ = FreeSpace(kFreeCell, kFreeSide);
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
}

void FootprintGuard::set_scan_age(double seconds) {
  scan_age_ = std::isfinite(seconds) && seconds >= 0
                  ? std::min(seconds, kMaxScanLatency * ctx_.control_period)
                  : -1.0;
}

void FootprintGuard::clear() {
  map_x_.clear();
  map_y_.clear();
  x_ = y_ = theta_ = 0;
  has_speeds_ = false;
  v_ = omega_ = 0;
  has_command_ = false;
  command_v_ = command_omega_ = 0;
  blocked_ = backup_left_ = 0;
  backed_up_ = false;
  driven_ = 0;
  hist_count_ = 0;
  free_.clear();
  work_x_.clear();
  work_y_.clear();
  sv_x_ = sv_y_ = sv_th_ = sw_x_ = sw_y_ = sw_th_ = 0;
  map_s_.clear();
  work_u_.clear();
  work_now_.clear();
  unc_x_.clear();
  unc_y_.clear();
}

bool FootprintGuard::keep(double x, double y, bool always) {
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

void FootprintGuard::keep_sens(double svx, double svy, double swx, double swy) {
  next_s_.push_back(svx);
  next_s_.push_back(svy);
  next_s_.push_back(swx);
  next_s_.push_back(swy);
}

void FootprintGuard::sensitivity_step(double x0, double y0, double th0) {
  // First order in the scale errors: a forward-speed error stretches the step (dx, dy); a
  // rotational one stretches its turn and swings the step by half of it. Each step also turns
  // the motion after it by the heading's own sensitivity.
  const double dx = x_ - x0, dy = y_ - y0, dth = theta_ - th0;
  sv_x_ += dx - sv_th_ * dy;
  sv_y_ += dy + sv_th_ * dx;
  sw_x_ += -(sw_th_ + dth / 2) * dy;
  sw_y_ += (sw_th_ + dth / 2) * dx;
  sw_th_ += dth;
}

void FootprintGuard::advance(double v, double omega) {
  const double period = ctx_.control_period;
  if (!has_command_) {
    const double x0 = x_, y0 = y_, th0 = theta_;
    integrate((v_ + v) / 2, (omega_ + omega) / 2, period, &x_, &y_, &theta_);
    if (odom_tol_ > 0) sensitivity_step(x0, y0, th0);
    return;
  }
  // Wheel speeds (rad/s) at the start, measured now, and their references (Eqs. 1-2).
  const double radius = chair_.wheel_radius, d = chair_.half_track;
  const double left0 = (v_ - omega_ * d) / radius, right0 = (v_ + omega_ * d) / radius;
  const double left1 = (v - omega * d) / radius, right1 = (v + omega * d) / radius;
  double ref_left = 0, ref_right = 0;
  wheel_references(command_v_, command_omega_, chair_, &ref_left, &ref_right);
  const int steps = chair_.motor_steps;
  const double h = period / steps;
  // Where the motor model ends, so that its path can be corrected to end at the measurement.
  double left = left0, right = right0;
  for (int k = 0; k < steps; ++k) {
    left = respond(left, ref_left, motor_);
    right = respond(right, ref_right, motor_);
  }
  const double fix_left = left1 - left, fix_right = right1 - right;
  left = left0;
  right = right0;
  for (int k = 1; k <= steps; ++k) {
    left = respond(left, ref_left, motor_);
    right = respond(right, ref_right, motor_);
    const double share = static_cast<double>(k) / steps;
    const double l = left + share * fix_left, r = right + share * fix_right;
    const double x0 = x_, y0 = y_, th0 = theta_;
    move((l + r) * radius / 2, (r - l) * radius / (2 * d), h, std::cos(theta_),
         std::sin(theta_), &x_, &y_, &theta_);
    if (odom_tol_ > 0) sensitivity_step(x0, y0, th0);
  }
}

double FootprintGuard::too_close(double bearing) const {
  // March out along the beam from the mount to the first point kTooClose off the footprint.
  const double dx = std::cos(bearing), dy = std::sin(bearing);
  for (double r = 0; r < ctx_.range_min; r += kTooClose / 2) {
    if (outside2(chair_.lidar_x + r * dx, chair_.lidar_y + r * dy) >= kTooClose * kTooClose)
      return r;
  }
  return ctx_.range_min;
}

void FootprintGuard::observe(const float* ranges, double v_chair, double omega_chair) {
  if (!enabled()) return;
  const bool starting = !has_speeds_;  // the run's first scan
  if (has_speeds_) {
    advance(v_chair, omega_chair);
    driven_ = std::max(0.0, driven_ + (v_ + v_chair) / 2 * ctx_.control_period);
  }
  v_ = v_chair;
  omega_ = omega_chair;
  has_speeds_ = true;
  const double c = std::cos(theta_), s = std::sin(theta_);
  // Where the chair was when the LiDAR took this scan: scan_latency observe() calls ago, or
  // set_scan_age()'s age, between two calls' poses (the oldest pose there is early in a run).
  hist_head_ = (hist_head_ + 1) % kPoseHistory;
  hist_x_[hist_head_] = x_;
  hist_y_[hist_head_] = y_;
  hist_theta_[hist_head_] = theta_;
  hist_count_ = std::min(hist_count_ + 1, kPoseHistory);
  const double periods = std::min(
      scan_age_ >= 0 ? scan_age_ / ctx_.control_period : static_cast<double>(spec_.scan_latency),
      static_cast<double>(hist_count_ - 1));
  const int newer = static_cast<int>(std::floor(periods));
  const double w = periods - newer;  // toward the pose one call older
  const int then = (hist_head_ - newer + kPoseHistory) % kPoseHistory;
  double sx = hist_x_[then], sy = hist_y_[then], sth = hist_theta_[then];
  if (w > 0) {
    const int before = (then - 1 + kPoseHistory) % kPoseHistory;
    sx += w * (hist_x_[before] - sx);
    sy += w * (hist_y_[before] - sy);
    sth += w * (hist_theta_[before] - sth);  // headings accumulate: no wrap between them
  }
  const double sc = std::cos(sth), ss = std::sin(sth);
  const bool moved = sx != x_ || sy != y_ || sth != theta_;  // the scan is from another pose
  ++stamp_;
  next_x_.clear();
  next_y_.clear();
  next_s_.clear();
  const bool tol = odom_tol_ > 0;
  // A point of this scan, in the odometry frame: with a tolerance, its sensitivity is the
  // scan pose's (that of the pose now, a period or two off at most, to first order).
  auto keep_new = [&](double mx, double my, bool always = false) {
    if (!keep(mx, my, always) || !tol) return;
    keep_sens(sv_x_ - sv_th_ * (my - sy), sv_y_ + sv_th_ * (mx - sx),
              sw_x_ - sw_th_ * (my - sy), sw_y_ + sw_th_ * (mx - sx));
  };
  if (spec_.seen_only) {
    // Where the footprint stands is free; at a run's start, so is start_free around it.
    const double grow = starting ? spec_.start_free : 0.0;
    free_.mark_rectangle(x_, y_, c, s, chair_.length / 2 + grow, chair_.width / 2 + grow);
  }

  // This scan's returns first: they win their cells. Each group's return, in the chair frame.
  int groups = 0;
  for (int first = 0; first < ctx_.beams; first += stride_, ++groups) {
    group_ok_[static_cast<size_t>(groups)] = 0;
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
    const double ca = beam_c_[static_cast<size_t>(best)], sa = beam_s_[static_cast<size_t>(best)];
    if (spec_.seen_only) mark_ray(sx, sy, sc, ss, ca, sa, range);
    group_ok_[static_cast<size_t>(groups)] = 1;
    double gx = chair_.lidar_x + range * ca, gy = chair_.lidar_y + range * sa;
    if (near && moved) {
      // Too close to tell where: something at the LiDAR's window, taken as touching the
      // footprint now (placed where the chair was, it could lie inside the footprint now).
      const double wx = x_ + c * gx - s * gy - sx, wy = y_ + s * gx + c * gy - sy;
      gx = sc * wx + ss * wy;
      gy = -ss * wx + sc * wy;
    }
    group_x_[static_cast<size_t>(groups)] = gx;
    group_y_[static_cast<size_t>(groups)] = gy;
  }
  // Two neighbouring returns closer than kJoin are taken as one surface, filled in every kCell:
  // a wall seen at a glancing angle has its returns centimetres apart, and a footprint corner
  // could otherwise pass between them. Where the two faces of a corner meet between them, the
  // fill goes through the corner, not along the chord that cuts it.
  auto fill = [&](double x0, double y0, double x1, double y1) {
    const int pieces = static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0) / kCell));
    for (int j = 1; j < pieces; ++j) {
      const double qx = x0 + (x1 - x0) * j / pieces, qy = y0 + (y1 - y0) * j / pieces;
      keep_new(sx + sc * qx - ss * qy, sy + ss * qx + sc * qy);
    }
  };
  for (int g = 0; g < groups; ++g) {
    const size_t k = static_cast<size_t>(g);
    if (!group_ok_[k]) continue;
    if (joined(g - 1)) {
      double cx = 0, cy = 0;
      if (corner(g - 1, &cx, &cy)) {
        // Kept whatever else its cell holds: a point a few millimetres behind the tip would
        // otherwise stand for it.
        keep_new(sx + sc * cx - ss * cy, sy + ss * cx + sc * cy, true);
        fill(group_x_[k - 1], group_y_[k - 1], cx, cy);
        fill(cx, cy, group_x_[k], group_y_[k]);
      } else {
        fill(group_x_[k - 1], group_y_[k - 1], group_x_[k], group_y_[k]);
      }
    }
    keep_new(sx + sc * group_x_[k] - ss * group_y_[k], sy + ss * group_x_[k] + sc * group_y_[k]);
  }
  // Then the remembered points this scan neither moved out of memory nor saw through.
  const double memory2 = spec_.memory * spec_.memory;
  for (size_t i = 0; i < map_x_.size(); ++i) {
    const double dx = map_x_[i] - x_, dy = map_y_[i] - y_;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    if (lx * lx + ly * ly > memory2) continue;
    // Inside the footprint: not an obstacle (the chair would be on it), but range noise.
    if (inside(lx, ly)) continue;
    // Its bearing and range from the LiDAR where the scan was taken.
    const double tx = map_x_[i] - sx, ty = map_y_[i] - sy;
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
      confirmed = tol && r < ctx_.range_max && r >= dist - kSeeThrough;
    }
    if (confirmed) {
      keep_new(map_x_[i], map_y_[i]);
    } else if (keep(map_x_[i], map_y_[i]) && tol) {
      keep_sens(map_s_[4 * i], map_s_[4 * i + 1], map_s_[4 * i + 2], map_s_[4 * i + 3]);
    }
  }
  map_x_.swap(next_x_);
  map_y_.swap(next_y_);
  map_s_.swap(next_s_);

  // The points within reach, in the current chair frame.
  work_x_.clear();
  work_y_.clear();
  work_u_.clear();
  work_now_.clear();
  unc_x_.clear();
  unc_y_.clear();
  const double reach2 = reach_ * reach_;
  for (size_t i = 0; i < map_x_.size(); ++i) {
    const double dx = map_x_[i] - x_, dy = map_y_[i] - y_;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    if (lx * lx + ly * ly > reach2) continue;
    // Inside the footprint, as a return placed where the chair was at an old scan can be: not
    // an obstacle (the chair would be on it), and its clearance of 0 would let anything pass.
    if (inside(lx, ly)) continue;
    work_x_.push_back(static_cast<float>(lx));
    work_y_.push_back(static_cast<float>(ly));
    if (!tol) continue;
    // How far the point may be from where it is kept, per unit scale error: its own
    // sensitivity less the pose's, in the chair frame. A forward-speed error moves it along
    // a (mostly the way the chair drove, which leaves a jamb beside it where it is): the point
    // stands for a segment of sub-points 1 cm apart; a rotational error is a disc around each.
    const double* m = &map_s_[4 * i];
    const double jvx = m[0] - sv_x_ + sv_th_ * dy, jvy = m[1] - sv_y_ - sv_th_ * dx;
    const double jwx = m[2] - sw_x_ + sw_th_ * dy, jwy = m[3] - sw_y_ - sw_th_ * dx;
    const double ax = odom_tol_ * (c * jvx + s * jvy), ay = odom_tol_ * (-s * jvx + c * jvy);
    const double a = std::hypot(ax, ay), disc = odom_tol_ * std::hypot(jwx, jwy);
    const int pieces = a < kSubSpacing / 4 ? 0 : static_cast<int>(std::ceil(2 * a / kSubSpacing));
    const double r = disc + (pieces == 0 ? a : a / pieces);
    for (int j = 0; j <= pieces; ++j) {
      const double f = pieces == 0 ? 0.0 : -1.0 + 2.0 * j / pieces;
      const double ux = lx + f * ax, uy = ly + f * ay;
      unc_x_.push_back(static_cast<float>(ux));
      unc_y_.push_back(static_cast<float>(uy));
      work_u_.push_back(static_cast<float>(r));
      work_now_.push_back(static_cast<float>(std::sqrt(outside2(ux, uy)) - r));
    }
  }
}

bool FootprintGuard::joined(int g) const {
  if (g < 0 || g + 1 >= static_cast<int>(group_ok_.size())) return false;
  const size_t a = static_cast<size_t>(g), b = a + 1;
  return group_ok_[a] && group_ok_[b] &&
         std::hypot(group_x_[b] - group_x_[a], group_y_[b] - group_y_[a]) < kJoin;
}

bool FootprintGuard::corner(int g, double* cx, double* cy) const {
  // Face A through the returns of groups g - 1 and g, face B through those of g + 1 and g + 2,
  // each joined to the next; their intersection, beyond g on A and before g + 1 on B.
  if (!joined(g - 1) || !joined(g) || !joined(g + 1)) return false;
  const size_t a = static_cast<size_t>(g), b = a + 1;
  const double ax = group_x_[a], ay = group_y_[a], bx = group_x_[b], by = group_y_[b];
  const double dax = ax - group_x_[a - 1], day = ay - group_y_[a - 1];  // along A, toward g
  const double dbx = bx - group_x_[b + 1], dby = by - group_y_[b + 1];  // along B, toward g + 1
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

void FootprintGuard::mark_ray(double x, double y, double c, double s, double bc, double bs,
                              double range) {
  const double r = std::min(range, kSeenRange);
  const double ex = chair_.lidar_x + r * bc;
  const double ey = chair_.lidar_y + r * bs;
  free_.mark_segment(x + c * chair_.lidar_x - s * chair_.lidar_y,
                     y + s * chair_.lidar_x + c * chair_.lidar_y, x + c * ex - s * ey,
                     y + s * ex + c * ey);
}

bool FootprintGuard::known_free(double x, double y) const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return spec_.seen_only && free_.known_free(x_ + c * x - s * y, y_ + s * x + c * y);
}

bool FootprintGuard::path_known_free(int n, double x_limit) const {
  trig(n);
  const double c = std::cos(theta_), s = std::sin(theta_);
  const double skip2 = kKnownSkip * kKnownSkip;
  // An edge point moves less than a cell between two poses: its cell, once found known free,
  // is not looked up again while it stays in it.
  std::fill(seen_i_.begin(), seen_i_.end(), std::numeric_limits<int64_t>::min());
  for (int k = 0; k < n; ++k) {
    const size_t q = static_cast<size_t>(k);
    const double px = path_x_[q], py = path_y_[q], pc = path_c_[q], ps = path_s_[q];
    for (size_t i = 0; i < outline_x_.size(); ++i) {
      // The edge point in the current chair frame, then in the odometry frame.
      const double x = px + pc * outline_x_[i] - ps * outline_y_[i];
      const double y = py + ps * outline_x_[i] + pc * outline_y_[i];
      if (x >= x_limit || outside2(x, y) <= skip2) continue;
      const int64_t ci = free_.index(x_ + c * x - s * y), cj = free_.index(y_ + s * x + c * y);
      if (ci == seen_i_[i] && cj == seen_j_[i]) continue;
      if (!free_.known_free_cell(ci, cj)) return false;
      seen_i_[i] = ci;
      seen_j_[i] = cj;
    }
  }
  return true;
}

double FootprintGuard::clearance_now() const {
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < work_x_.size(); ++i) {
    best2 = std::min(best2, outside2(work_x_[i], work_y_[i]));
  }
  return std::sqrt(best2);
}

int FootprintGuard::predict(double v, double omega) const {
  const ChairModel& c = chair_;
  const double half_diag = std::hypot(c.length / 2, c.width / 2);
  const double h = ctx_.control_period / c.motor_steps;  // s between two motor updates
  // Fast enough sampling: the footprint moves at most kSampleFraction * margin per sample.
  const double speed = std::max(std::abs(v), std::abs(v_)) +
                       std::max(std::abs(omega), std::abs(omega_)) * half_diag;
  const double step = std::max(kSampleFraction * std::max(spec_.margin, 0.01), 1e-3);
  const int per_update =
      std::min(kMaxPerUpdate, std::max(1, static_cast<int>(std::ceil(speed * h / step))));
  const int hold_updates = static_cast<int>(std::ceil(spec_.horizon / h - 1e-9));
  // Wheel speeds (rad/s) from (V, Omega): w_R = (V + Omega d) / R, w_L = (V - Omega d) / R.
  double right = (v_ + omega_ * c.half_track) / c.wheel_radius;
  double left = (v_ - omega_ * c.half_track) / c.wheel_radius;
  double hold_left = 0, hold_right = 0;
  wheel_references(v, omega, c, &hold_left, &hold_right);
  double x = 0, y = 0, th = 0;
  int n = 0;
  trig_ready_ = 0;
  for (int k = 0; n + per_update <= kMaxSamples; ++k) {
    const bool holding = k < hold_updates;  // then braking: command (0, 0)
    if (!holding && std::abs(right) < kStopped && std::abs(left) < kStopped) break;
    right = respond(right, holding ? hold_right : 0.0, motor_);
    left = respond(left, holding ? hold_left : 0.0, motor_);
    const double vk = (right + left) * c.wheel_radius / 2;
    const double wk = (right - left) * c.wheel_radius / (2 * c.half_track);
    const double x0 = x, y0 = y, th0 = th, c0 = std::cos(th0), s0 = std::sin(th0);
    for (int j = 1; j <= per_update; ++j) {  // samples along this update's motion
      x = x0;
      y = y0;
      th = th0;
      move(vk, wk, h * j / per_update, c0, s0, &x, &y, &th);
      path_x_[static_cast<size_t>(n)] = x;
      path_y_[static_cast<size_t>(n)] = y;
      path_th_[static_cast<size_t>(n)] = th;
      ++n;
    }
  }
  return n;
}

double FootprintGuard::predicted_clearance(double v, double omega, double floor) const {
  if (work_x_.empty()) return std::numeric_limits<double>::infinity();
  return clearance_along(predict(v, omega), floor);
}

void FootprintGuard::trig(int n) const {
  for (; trig_ready_ < n; ++trig_ready_) {
    const size_t k = static_cast<size_t>(trig_ready_);
    const double th = path_th_[k];
    path_c_[k] = std::cos(th);
    path_s_[k] = std::sin(th);
  }
}

void FootprintGuard::path_box(int k0, int k1, double* lo_x, double* hi_x, double* lo_y,
                              double* hi_y) const {
  *lo_x = *lo_y = kInf;
  *hi_x = *hi_y = -kInf;
  for (int k = k0; k < k1; ++k) {
    const size_t q = static_cast<size_t>(k);
    *lo_x = std::min(*lo_x, path_x_[q]);
    *hi_x = std::max(*hi_x, path_x_[q]);
    *lo_y = std::min(*lo_y, path_y_[q]);
    *hi_y = std::max(*hi_y, path_y_[q]);
  }
}

double FootprintGuard::clearance_along(int n, double floor) const {
  if (work_x_.empty() || n == 0) return std::numeric_limits<double>::infinity();
  // With a floor, only points that can come within it of a footprint on a chunk of the path
  // matter: those within half diagonal + floor of the chunk's bounding box.
  const double pad = std::hypot(chair_.length / 2, chair_.width / 2) + floor;
  const double floor2 = floor > 0 ? floor * floor : -1;
  const int chunk = floor > 0 ? kClearanceChunk : n;
  double best2 = std::numeric_limits<double>::infinity();
  for (int k0 = 0; k0 < n; k0 += chunk) {
    const int k1 = std::min(n, k0 + chunk);
    trig(k1);
    double lo_x, hi_x, lo_y, hi_y;
    path_box(k0, k1, &lo_x, &hi_x, &lo_y, &hi_y);
    for (size_t i = 0; i < work_x_.size(); ++i) {
      const double px = work_x_[i], py = work_y_[i];
      if (floor > 0 &&
          (px < lo_x - pad || px > hi_x + pad || py < lo_y - pad || py > hi_y + pad))
        continue;
      for (int k = k0; k < k1; ++k) {
        const size_t q = static_cast<size_t>(k);
        const double dx = px - path_x_[q], dy = py - path_y_[q];
        best2 = std::min(best2, outside2(path_c_[q] * dx + path_s_[q] * dy,
                                         -path_s_[q] * dx + path_c_[q] * dy));
      }
      if (best2 < floor2) return std::sqrt(best2);
    }
  }
  return std::sqrt(best2);
}

bool FootprintGuard::apply(double* v, double* omega, double v_user, double omega_user) {
  const bool forward = v_user > kForwardShare * ctx_.v_max;
  if (!forward) backup_left_ = 0;  // the user let go: no back-up
  backed_up_ = backup_left_ > 0 && back_up(omega_user, v, omega);
  const bool changed = backed_up_ || choose(v, omega);
  // Step 6: count the periods the chair stays at rest while the user asks to go forward.
  const bool held = forward && !backed_up_ && std::abs(v_) < kAtRest && *v < kAtRest;
  blocked_ = held && spec_.backup_after > 0 ? blocked_ + 1 : 0;
  const double period = ctx_.control_period;
  if (blocked_ > 0 && blocked_ * period >= spec_.backup_after - 1e-9) {
    // Only back where the LiDAR has seen: what the footprint covers now was ahead of it once
    // the chair has driven its length.
    blocked_ = 0;
    const double distance = std::min(spec_.backup_distance, driven_ - chair_.length);
    backup_left_ = std::max(
        0, static_cast<int>(std::floor(distance / (spec_.backup_speed * period) + 1e-9)));
  }
  has_command_ = true;
  command_v_ = *v;
  command_omega_ = *omega;
  return changed;
}

bool FootprintGuard::back_up(double omega_user, double* v, double* omega) {
  if (!enabled() || work_x_.empty()) {  // nothing within reach: no trap to back out of
    backup_left_ = 0;
    return false;
  }
  const double need = needed_clearance();
  const double steer = std::min(std::max(omega_user, -ctx_.omega_max), ctx_.omega_max);
  for (double w : {steer, 0.0}) {
    if (passes(-spec_.backup_speed, w, need, kInf)) {  // reversing: the whole edge is checked
      *v = -spec_.backup_speed;
      *omega = w;
      --backup_left_;
      return true;
    }
  }
  backup_left_ = 0;
  return false;
}

double FootprintGuard::needed_clearance() const {
  // Keep the margin; inside it, keep half the clearance there is, and never come closer than
  // kFloor (or than now, if closer already).
  const double now = clearance_now();
  return std::min(spec_.margin, std::max(now / 2, std::min(now, kFloor)));
}

bool FootprintGuard::uncertain_passes(int n, double need) const {
  // Each point keeps its uncertainty plus the clearance step 5 asks of all, or, if its own
  // uncertain clearance is less already, step 5's rule on that: never come closer than now.
  const size_t count = unc_x_.size();
  work_t_.resize(count);
  double t_max = 0;
  for (size_t i = 0; i < count; ++i) {
    const double now = work_now_[i];
    const double own = now <= 0 ? now : std::min(spec_.margin, std::max(now / 2, std::min(now, kFloor)));
    const double t = std::min(need, own) + work_u_[i];
    work_t_[i] = static_cast<float>(t);
    t_max = std::max(t_max, t);
  }
  if (t_max <= 0 || n == 0) return true;
  const double pad = std::hypot(chair_.length / 2, chair_.width / 2) + t_max;
  for (int k0 = 0; k0 < n; k0 += kClearanceChunk) {
    const int k1 = std::min(n, k0 + kClearanceChunk);
    trig(k1);
    double lo_x, hi_x, lo_y, hi_y;
    path_box(k0, k1, &lo_x, &hi_x, &lo_y, &hi_y);
    for (size_t i = 0; i < count; ++i) {
      const double t = work_t_[i];
      if (t <= 0) continue;
      const double px = unc_x_[i], py = unc_y_[i];
      if (px < lo_x - pad || px > hi_x + pad || py < lo_y - pad || py > hi_y + pad) continue;
      const double t2 = t * t;
      for (int k = k0; k < k1; ++k) {
        const size_t q = static_cast<size_t>(k);
        const double dx = px - path_x_[q], dy = py - path_y_[q];
        if (outside2(path_c_[q] * dx + path_s_[q] * dy, -path_s_[q] * dx + path_c_[q] * dy) < t2)
          return false;
      }
    }
  }
  return true;
}

bool FootprintGuard::passes(double v, double omega, double need, double x_limit) const {
  const int n = predict(v, omega);
  if (odom_tol_ > 0 ? !uncertain_passes(n, need) : clearance_along(n, need) < need) return false;
  return !spec_.seen_only || path_known_free(n, x_limit);
}

bool FootprintGuard::choose(double* v, double* omega) const {
  if (!enabled() || work_x_.empty()) return false;
  const double need = needed_clearance();
  // Ahead of the LiDAR is this scan's view: what is there and not a point is free.
  if (passes(*v, *omega, need, chair_.lidar_x)) return false;

  constexpr std::array<double, 5> kScales = {1.0, 0.75, 0.5, 0.25, 0.0};
  constexpr int kTurns = 11;
  struct Candidate {
    double cost, v, omega;
    int order;  // ties keep the grid's order
  };
  std::array<Candidate, kScales.size() * (kTurns + 1)> candidates{};
  size_t n = 0;
  for (double scale : kScales) {
    if (scale < 1 && *v == 0) break;  // every scale of a stop is the same
    for (int t = 0; t <= kTurns; ++t) {
      const double o = t == kTurns ? *omega
                                   : ctx_.omega_max * (-1.0 + 2.0 * t / (kTurns - 1));
      if (scale == 1 && o == *omega) continue;  // the command itself, which failed
      const double dv = (scale * *v - *v) / ctx_.v_max, dw = (o - *omega) / ctx_.omega_max;
      candidates[n] = {dv * dv + dw * dw, scale * *v, o, static_cast<int>(n)};
      ++n;
    }
  }
  std::sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Candidate& a, const Candidate& b) {
              return a.cost < b.cost || (a.cost == b.cost && a.order < b.order);
            });
  const Candidate* chosen = nullptr;
  for (size_t i = 0; i < n && chosen == nullptr; ++i) {
    if (passes(candidates[i].v, candidates[i].omega, need, chair_.lidar_x))
      chosen = &candidates[i];
  }
  if (chosen == nullptr) {  // none keeps the clearance: the emergency stop
    *v = 0;
    *omega = 0;
    return true;
  }
  const Candidate& best = *chosen;
  *v = best.v;
  *omega = best.omega;
  return true;
}

}  // namespace cdds::deploy
